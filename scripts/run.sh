#!/usr/bin/env bash
# README command 1: set up a fresh machine, build what the main job needs (the clothbench
# program only), and run it: the eight-configuration flattening benchmark (thesis 3.7), both
# perception methods, with its tables and plots.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target clothbench
out=${1:-out/flatten8/run}
./build/apps/clothbench run flatten8 -j "$(nproc)" --out "$out"
echo "main job done: tables in $out/tables.md, plots $out/*.svg, records $out/trials.jsonl" >&2
