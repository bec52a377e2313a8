#!/usr/bin/env bash
# README command 1: set up a fresh machine, build, and run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=out/demo
mkdir -p "$out"
./build/apps/clothbench crumple --seed 1 --drops 3 --out "$out/crumpled.snap"
./build/apps/clothbench render "$out/crumpled.snap" --out "$out/render"
echo "main job: pictures, camera file and point cloud in $out/render" >&2
