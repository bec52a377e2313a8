#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ into ./build-fuzz (clang, ASan + UBSan) and runs each
# for N executions from a copy of its committed corpus fuzz/corpus/<name>/ (docs/fuzzing.md).
# Usage: scripts/fuzz.sh [N] [TARGET...]   N defaults to 1000000; no TARGET: all of them.
# Environment: FUZZ_TIMEOUT (seconds per input, default 10), FUZZ_MAX_TIME (seconds per target,
# default none: a slow target stops there with fewer than N executions), FUZZ_JOBS (build jobs,
# default 1).
# Prints one row per target and exits non-zero on any crash, hang or sanitizer report; the
# input that caused it is kept in build-fuzz/fuzz-findings/<target>/, the log in
# build-fuzz/fuzz-logs/<target>.log.
set -euo pipefail
cd "$(dirname "$0")/.."

runs=${1:-1000000}
shift || true
all_targets=(snapshot_fuzz material_yaml_fuzz garment_pattern_fuzz camera_yaml_fuzz
             depth_png_fuzz urdf_fuzz trials_reader_fuzz simple_message_fuzz)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
timeout_s=${FUZZ_TIMEOUT:-10}
max_time=${FUZZ_MAX_TIME:-0}
build=build-fuzz

if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCB_BUILD_FUZZERS=ON -DCB_BUILD_TESTS=OFF -DCB_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" -j "${FUZZ_JOBS:-1}" --target "${targets[@]}" >/dev/null

mkdir -p "$build/fuzz-logs" "$build/fuzz-findings"
work=$(mktemp -d "${TMPDIR:-/tmp}/cb_fuzz_run.XXXXXX")
trap 'rm -rf "$work"' EXIT
# stop at the first UB report (with a stack), keep leak checks on
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
# leaks inside system libraries we cannot fix (fuzz/lsan.supp says which and why)
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}

rows=()
failed=0
for t in "${targets[@]}"; do
  name=${t%_fuzz}
  corpus="$work/$name"
  mkdir -p "$corpus"
  cp fuzz/corpus/"$name"/* "$corpus"/
  findings="$build/fuzz-findings/$t"
  mkdir -p "$findings"
  log="$build/fuzz-logs/$t.log"
  start=$(date +%s.%N)
  set +e
  # stdin from /dev/null: a reader led to open /dev/stdin must not wait for a terminal
  "$build/fuzz/$t" -runs="$runs" -timeout="$timeout_s" -max_total_time="$max_time" \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" \
    </dev/null >"$log" 2>&1
  rc=$?
  set -e
  end=$(date +%s.%N)
  wall=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  if [ -z "$execs" ]; then  # stopped by a finding: the last status line
    execs=$(grep -o '^#[0-9]*' "$log" | tail -1 | tr -d '#')
  fi
  execs=${execs:-0}
  rate=$(awk -v n="$execs" -v w="$wall" 'BEGIN { printf "%.0f", (w > 0) ? (n / w) : 0 }')
  sanitizer=$(grep -cE '^==[0-9]+==ERROR: (Address|Leak)Sanitizer|runtime error:' "$log" || true)
  hangs=$(grep -c 'ERROR: libFuzzer: timeout' "$log" || true)
  crashes=0
  if [ "$rc" -ne 0 ] && [ "$sanitizer" -eq 0 ] && [ "$hangs" -eq 0 ]; then crashes=1; fi
  [ "$rc" -ne 0 ] && failed=1
  rows+=("$(printf '%-22s %12s %9s %8s %6s %10s %9s' "$t" "$execs" "$rate" "$crashes" "$hangs" \
    "$sanitizer" "$wall")")
  if [ "$rc" -ne 0 ]; then
    echo "fuzz: $t found a problem (exit $rc); log $log, input in $findings/" >&2
    grep -m3 -E '^==[0-9]+== ?ERROR|runtime error|terminate called|what\(\)|Assertion' "$log" \
      >&2 || true
  fi
done

printf '%-22s %12s %9s %8s %6s %10s %9s\n' target executions exec/s crashes hangs sanitizer \
  wall_s
printf '%s\n' "${rows[@]}"
exit "$failed"
