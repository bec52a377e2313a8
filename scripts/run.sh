#!/usr/bin/env bash
# README command 1: set up a fresh machine, build, and run the main job: the eight-configuration
# flattening benchmark (thesis 3.7), both perception methods, with its tables and plots.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${1:-out/flatten8/run}
./build/apps/clothbench run flatten8 -j "$(nproc)" --out "$out"
echo "main job done: tables in $out/tables.md, plots $out/*.svg, records $out/trials.jsonl" >&2
