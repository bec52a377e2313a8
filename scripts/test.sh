#!/usr/bin/env bash
# README command 2: set up a fresh machine, build, and pass the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)" --timeout 600
