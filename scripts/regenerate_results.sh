#!/usr/bin/env bash
# Regenerates every committed result under results/ at one revision, in the order the evaluation
# discipline needs (docs/reports.md, "Tuning and evaluation sets"):
#   1. the flatness calibration (20 grasp-drops, seed 1);
#   2. the tuning sweeps on tuning sets only (results/tuning/): random flatten states of base seed
#      1001 and the towels-tuning towels (seeds 901-908), never an evaluation state;
#   3. the evaluation runs: flatten8 reference (the committed eight), random64 (base seed 1),
#      grasping, dual-arm benchmark8 (+ the thesis's pull), 30 towels, garments;
#   4. the CI flatness baseline.
# Usage: scripts/regenerate_results.sh [step ...]   (steps: calibrate tuning flatten grasp dual
# garments baseline; default all). Needs a build (scripts/build.sh). Takes about an hour on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
B=./build/apps/clothbench
J=${JOBS:-2}
steps=("$@")
[ ${#steps[@]} -eq 0 ] && steps=(calibrate tuning flatten grasp dual garments baseline)

fresh() { rm -rf "$1"; mkdir -p "$(dirname "$1")"; }
has() { local s; for s in "${steps[@]}"; do [ "$s" = "$1" ] && return 0; done; return 1; }

if has calibrate; then
  $B calibrate flatness
fi

if has tuning; then
  # Pull length per unit wrinkle score (policies/flattening), both methods, 8 tuning states.
  for m in 0.006 0.012 0.024; do
    fresh results/tuning/metres_per_score/$m
    $B run flatten8 --configs random:8 --seed 1001 --metres-per-score $m -j $J --no-strips \
      --out results/tuning/metres_per_score/$m
  done
  # Sensitivity of the pull's clip limits (policies/flattening/single_arm.h); the defaults
  # (0.01, 0.20) are the metres_per_score/0.012 run.
  for m in 0.005 0.02; do
    fresh results/tuning/min_pull/$m
    $B run flatten8 --configs random:8 --seed 1001 --min-pull $m -j $J --no-strips \
      --out results/tuning/min_pull/$m
  done
  for m in 0.10 0.30; do
    fresh results/tuning/max_pull/$m
    $B run flatten8 --configs random:8 --seed 1001 --max-pull $m -j $J --no-strips \
      --out results/tuning/max_pull/$m
  done
  # Dual-arm pulling gain (policies/dual_arm), 8 tuning towels, dual arm only.
  for g in 1 2.33867 3; do
    fresh results/tuning/pull_gain/$g
    $B run dual-arm --suite towels-tuning --policies dual --pull-gain $g -j $J --pictures none \
      --out results/tuning/pull_gain/$g
  done
  # Gripper lean (policies/dual_arm/flattening_poses.h); 20 deg is the pull_gain/2.33867 run.
  for l in 10 15 25; do
    fresh results/tuning/lean_deg/$l
    $B run dual-arm --suite towels-tuning --policies dual --lean-deg $l -j $J --pictures none \
      --out results/tuning/lean_deg/$l
  done
fi

if has flatten; then
  fresh results/flatten8/reference
  $B run flatten8 -j $J --out results/flatten8/reference
  fresh results/flatten8/random64
  $B run flatten8 --configs random:64 --seed 1 -j $J --no-strips --out results/flatten8/random64
fi

if has grasp; then
  fresh results/grasp/reference
  $B run grasp --items all --trials 20 -j $J --seed 1 --out results/grasp/reference
fi

if has dual; then
  fresh results/dual_arm/benchmark8
  $B run dual-arm --suite benchmark8 -j $J --out results/dual_arm/benchmark8
  fresh results/dual_arm/benchmark8_thesis_pull
  $B run dual-arm --suite benchmark8 -j $J --pull-gain 1 --pictures none \
    --out results/dual_arm/benchmark8_thesis_pull
  fresh results/dual_arm/towels
  $B run dual-arm --suite towels -j $J --pictures none --out results/dual_arm/towels
fi

if has garments; then
  fresh results/garments/run
  $B run garments -j $J --out results/garments/run
fi

if has baseline; then
  $B regress flatten --baseline results/flatten8/ci_baseline.json --update
fi
