#!/usr/bin/env bash
# A real single-node Slurm cluster (docs/cluster.md, "Tested on a real cluster"): munged,
# slurmctld and slurmd started by hand on loopback with a temporary munge key, slurm.conf, state,
# spool and logs in a temporary folder; then
#   1. a small flatten8 study as a 4-task job array plus the merge job (clothbench slurm
#      --submit), its merged records and tables compared with the same study run on this
#      machine without Slurm (-j 2), and the two throughputs;
#   2. the failed-shard path: one task of a 2-task study cancelled mid-run (scancel: SIGTERM,
#      the task finishes the trial it is running and starts no other) leaves the merge job
#      cancelled, not pending; clothbench merge names the missing trial; resubmitting the task
#      resumes only its missing trial, and the merge then completes.
# Every daemon is stopped by its PID on exit, failure included. Exit code 77 (CTest
# SKIP_RETURN_CODE) with a message when Slurm is not installed or cannot run here.
#
# usage: slurm_cluster_test.sh CLOTHBENCH COMPARE_PY
# CB_SLURM_STUDY="RUN OPTIONS" replaces the options of the study of part 1 (flatten8 ...), e.g.
# CB_SLURM_STUDY="--max-iterations 30" for the whole flatten8 benchmark: a throughput figure.
set -uo pipefail

CB=${1:?usage: slurm_cluster_test.sh CLOTHBENCH COMPARE_PY}
COMPARE=${2:?usage: slurm_cluster_test.sh CLOTHBENCH COMPARE_PY}
SKIP=77
ARGS=(--only exp1,exp2,exp3,exp4 --max-iterations 3)  # 8 trials: 4 states x 2 methods
if [ -n "${CB_SLURM_STUDY:-}" ]; then read -r -a ARGS <<<"$CB_SLURM_STUDY"; fi
FAIL_ARGS=(--only exp1,exp2,exp3 --max-iterations 3)   # 6 trials: 2 shards of 3

skip() { echo "SKIPPED: $*"; status=$SKIP; exit "$SKIP"; }
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }

for tool in munged mungekey slurmctld slurmd sbatch squeue scontrol scancel sinfo python3; do
  command -v "$tool" >/dev/null 2>&1 ||
    skip "'$tool' not found: Slurm is not installed (Debian packages slurmctld slurmd" \
         "slurm-client munge; scripts/setup.sh installs them)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd must run as root to start jobs (run the tests as root)"
[ -x "$CB" ] || { echo "FAILED: no clothbench program at $CB"; exit 1; }

T=$(mktemp -d /tmp/clothbench-slurm.XXXXXX)
chmod 755 "$T"
PIDS=()
NAMES=()
status=1
cleanup() {
  local i pid
  # jobs still running (a failure mid-study) would outlive slurmd in their slurmstepd: cancel
  # every job of this test's cluster (SLURM_CONF names it) and let them end first
  if [ -n "${SLURM_CONF:-}" ] && [ -n "$(squeue -h 2>/dev/null)" ]; then
    scancel --quiet --user="$(id -un)" 2>/dev/null
    for _ in $(seq 150); do [ -n "$(squeue -h 2>/dev/null)" ] || break; sleep 0.1; done
  fi
  for ((i = ${#PIDS[@]} - 1; i >= 0; i--)); do
    pid=${PIDS[$i]}
    kill -TERM "$pid" 2>/dev/null || continue
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    if kill -0 "$pid" 2>/dev/null; then
      echo "cleanup: ${NAMES[$i]} (pid $pid) ignored SIGTERM for 10 s: SIGKILL"
      kill -KILL "$pid" 2>/dev/null
    fi
    wait "$pid" 2>/dev/null
  done
  [ ${#PIDS[@]} -gt 0 ] && echo "cleanup: stopped ${NAMES[*]} (pids ${PIDS[*]})"
  if [ "$status" -ne 0 ] && [ "$status" -ne "$SKIP" ]; then
    for f in "$T"/log/*.log "$T"/*/slurm/logs/*.out; do
      [ -f "$f" ] && { echo "--- $f (last 30 lines)"; tail -n 30 "$f"; }
    done
  fi
  rm -rf "$T"
}
trap 'cleanup' EXIT
trap 'exit 130' INT TERM
fail() { echo "FAILED: $*"; status=1; exit 1; }
start() {  # start NAME COMMAND...: a daemon in the foreground of a background job
  local name=$1; shift
  "$@" >"$T/log/$name.out" 2>&1 &
  PIDS+=($!)
  NAMES+=("$name")
}

# --- the cluster ------------------------------------------------------------------------------
mkdir -p "$T/state" "$T/spool" "$T/log" "$T/munge"
chmod 700 "$T/munge"
mungekey --create --keyfile="$T/munge/munge.key" --bits=1024 >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$T/munge/munge.key" bs=128 count=1 status=none
chmod 400 "$T/munge/munge.key"
# two free loopback ports, held open together so that they differ, then released for the daemons
read -r CTLD_PORT SLURMD_PORT < <(python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))')
CPUS=$(nproc)
MEM_MB=$(awk '/MemTotal/ { printf "%d", $2 / 1024 / 2 }' /proc/meminfo)
cat >"$T/slurm.conf" <<EOF
ClusterName=clothbench-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$CTLD_PORT
SlurmdPort=$SLURMD_PORT
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
KillWait=5
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$CPUS RealMemory=$MEM_MB State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
echo "cluster: $T, slurmctld on 127.0.0.1:$CTLD_PORT, slurmd on :$SLURMD_PORT, $CPUS CPUs"

t_up=$(now)
start munged munged -F --force --socket="$T/munge/munge.sock" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" --seed-file="$T/munge/seed"
for _ in $(seq 100); do [ -S "$T/munge/munge.sock" ] && break; sleep 0.1; done
munge -S "$T/munge/munge.sock" -n 2>/dev/null | unmunge -S "$T/munge/munge.sock" >/dev/null 2>&1 ||
  { skip "munged cannot run here (see $T/log/munged.out)"; }
start slurmctld slurmctld -D -f "$T/slurm.conf"
start slurmd slurmd -D -N localhost -f "$T/slurm.conf"
up=0
for _ in $(seq 300); do
  if [ "$(sinfo -h -N -o "%T" 2>/dev/null)" = idle ]; then up=1; break; fi
  for i in "${!PIDS[@]}"; do
    kill -0 "${PIDS[$i]}" 2>/dev/null || fail "${NAMES[$i]} exited during start-up"
  done
  sleep 0.1
done
[ "$up" -eq 1 ] || fail "the node did not become idle within 30 s: $(sinfo -N 2>&1)"
echo "daemons up (munged, slurmctld, slurmd; node idle) in $(since "$t_up") s"
sinfo

# Waits until no job of the given ids is in the queue; fails after $2 s.
wait_jobs() {
  local ids=$1 limit=$2 t0
  t0=$(now)
  # (captured, not piped into grep -q: with pipefail an early grep exit would end the wait)
  while [ -n "$(squeue -h -j "$ids" 2>/dev/null)" ]; do
    awk -v a="$t0" -v b="$(now)" -v l="$limit" 'BEGIN { exit !(b - a > l) }' &&
      fail "jobs $ids still queued after $limit s: $(squeue 2>&1)"
    sleep 0.2
  done
}
job_state() { scontrol show job "$1" | grep -o 'JobState=[A-Z_]*' | head -1 | cut -d= -f2; }
job_reason() { scontrol show job "$1" | grep -o 'Reason=[^ ]*' | head -1 | cut -d= -f2; }

# --- 1. a study as a 4-task array and its merge ----------------------------------------------
echo
echo "== the study (flatten8 ${ARGS[*]}) on this machine without Slurm (-j 2)"
t0=$(now)
"$CB" run flatten8 "${ARGS[@]}" -j 2 --out "$T/local" >"$T/log/local.out" 2>&1 ||
  fail "the local run failed: $(tail -n 5 "$T/log/local.out")"
local_s=$(since "$t0")
n_local=$(grep -c . "$T/local/trials.jsonl")
echo "local -j 2: $n_local trials in $local_s s"

echo
echo "== clothbench slurm flatten8 --shards 4 --cpus 1 --submit"
cd "$T" || fail "cd $T"
t0=$(now)
"$CB" slurm flatten8 --shards 4 --cpus 1 --out "$T/study" --submit -- "${ARGS[@]}" \
  >"$T/log/submit.out" 2>&1 || fail "clothbench slurm --submit: $(cat "$T/log/submit.out")"
cat "$T/log/submit.out"
array=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["array"])' \
  "$T/study/slurm/jobs.json")
merge=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["merge"])' \
  "$T/study/slurm/jobs.json")
grep -q -- '--array=0-3' "$T/study/slurm/shards.sbatch" || fail "no --array=0-3 in the script"
echo "submitted in $(since "$t0") s"
info=$(scontrol show job "$merge")
if [[ "$info" != *"Dependency=afterok:${array}_*"* ]]; then
  # slurmctld clears a dependency once it is satisfied: on a loaded machine the array may have
  # ended before scontrol answered. Accept that only if every array task has already ended and
  # the submission asked for the dependency.
  for k in 0 1 2 3; do
    case "$(job_state "${array}_$k")" in
      PENDING | RUNNING | CONFIGURING | COMPLETING | "")
        fail "merge job $merge does not depend on the array ($(since "$t0") s after submission): $info" ;;
    esac
  done
  grep -q -- '--dependency=afterok:' "$T/study/slurm/submit.sh" ||
    fail "submit.sh does not submit the merge with --dependency=afterok"
  echo "note: the array had ended before the merge's dependency was read ($(since "$t0") s);" \
       "slurmctld had cleared it"
fi
wait_jobs "$array" 600
array_s=$(since "$t0")
wait_jobs "$merge" 300
total_s=$(since "$t0")
for k in 0 1 2 3; do
  s=$(job_state "${array}_$k")
  [ "$s" = COMPLETED ] || fail "array task ${array}_$k ended $s"
done
[ "$(job_state "$merge")" = COMPLETED ] || fail "merge job $merge ended $(job_state "$merge")"
echo "array job $array: 4 tasks COMPLETED, wall $array_s s from submission;" \
     "merge job $merge COMPLETED, $total_s s from submission"
cat "$T"/study/slurm/logs/merge-*.out | grep -E '^(merged run|[0-9]+ trials|tables)'
python3 "$COMPARE" "$T/local" "$T/study/run" || fail "the merged run differs from the local run"
n_merged=$(grep -c . "$T/study/run/trials.jsonl")
awk -v n="$n_local" -v a="$local_s" -v m="$n_merged" -v b="$array_s" -v c="$total_s" 'BEGIN {
  printf "throughput (shared machine): local -j 2 %.1f trials/min; 4-task array %.1f trials/min" \
         " (%.1f with the merge); array / local = %.2f\n", 60 * n / a, 60 * m / b, 60 * m / c,
         (60 * m / b) / (60 * n / a) }'

# --- 2. a failed shard --------------------------------------------------------------------------
echo
echo "== the failed-shard path: a 2-task study, task 1 cancelled after its first trial"
"$CB" slurm flatten8 --shards 2 --cpus 1 --out "$T/failing" --submit -- "${FAIL_ARGS[@]}" \
  >"$T/log/submit2.out" 2>&1 || fail "clothbench slurm --submit: $(cat "$T/log/submit2.out")"
cat "$T/log/submit2.out"
array=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["array"])' \
  "$T/failing/slurm/jobs.json")
merge=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["merge"])' \
  "$T/failing/slurm/jobs.json")
shard1="$T/failing/shards/1"
t0=$(now)
until [ -f "$shard1/trials.jsonl" ] && [ "$(grep -c . "$shard1/trials.jsonl")" -ge 1 ]; do
  awk -v a="$t0" -v b="$(now)" 'BEGIN { exit !(b - a > 300) }' && fail "shard 1 wrote no record"
  sleep 0.05
done
scancel "${array}_1"
wait_jobs "$array" 300
for _ in $(seq 300); do
  [ "$(job_state "$merge")" = PENDING ] || break
  sleep 0.1
done
n1=$(grep -c . "$shard1/trials.jsonl")
echo "task ${array}_1 cancelled: $(job_state "${array}_1"), $n1 of 3 trials in its folder;" \
     "task ${array}_0: $(job_state "${array}_0")"
[ "$n1" -lt 3 ] || fail "the cancelled shard finished all its trials before the cancel"
grep -hE 'stopped|CANCELLED' "$T"/failing/slurm/logs/shard-1-"$array".out | sed 's/^/task 1 log: /'
echo "task ${array}_1: $(scontrol show job "${array}_1" | grep -o 'ExitCode=[0-9:]*')"
m_state=$(job_state "$merge")
echo "merge job $merge: $m_state ($(job_reason "$merge"))"
[ "$m_state" = CANCELLED ] || fail "the merge job is $m_state, not CANCELLED"
if "$CB" merge "$T/failing/run" "$T"/failing/shards/* --no-png >"$T/log/merge2.out" 2>&1; then
  fail "clothbench merge of the incomplete shards succeeded"
fi
echo "clothbench merge now says:"
grep -A3 'error' "$T/log/merge2.out"
grep -q "trials have no record" "$T/log/merge2.out" || fail "merge did not name the missing trial"

echo "resubmitting task 1 (its script resumes the folder) and the merge after it"
rid=$(sbatch --parsable --array=1 "$T/failing/slurm/shards.sbatch") || fail "sbatch --array=1"
rid=${rid%%;*}
mid=$(sbatch --parsable --dependency=afterok:"$rid" --kill-on-invalid-dep=yes \
  "$T/failing/slurm/merge.sbatch") || fail "sbatch merge"
mid=${mid%%;*}
wait_jobs "$rid,$mid" 600
[ "$(job_state "${rid}_1")" = COMPLETED ] || fail "resumed task ${rid}_1: $(job_state "${rid}_1")"
[ "$(job_state "$mid")" = COMPLETED ] || fail "second merge job $mid: $(job_state "$mid")"
log=$(ls "$T"/failing/slurm/logs/shard-1-"$rid".out)
grep -E 'trials run' "$log" | sed 's/^/resumed task: /'
grep -q "$((3 - n1)) trials run, 0 failed, $n1 skipped" "$log" ||
  fail "the resumed task did not run only its missing trials"
grep -E '^[0-9]+ trials from' "$T"/failing/slurm/logs/merge-"$mid".out | sed 's/^/merge: /'
[ "$(grep -c . "$T/failing/run/trials.jsonl")" -eq 6 ] || fail "the merged run lacks trials"

echo
echo "PASSED"
status=0
exit 0
