#!/usr/bin/env bash
# A long campaign for one libFuzzer target: JOBS processes on the fast build (libFuzzer + UBSan,
# no ASan) share runs/fuzz/NAME/ until together they have run RUNS inputs; then every input of
# that corpus and of the seeds is replayed once on the ASan + UBSan build. Prints the summed exec
# count, the replayed count and the time; resumable (a rerun continues from the corpus).
# Usage: scripts/run_fuzz_long.sh FAST_BUILD ASAN_BUILD NAME RUNS JOBS
set -uo pipefail
fast=$1 asan=$2 name=$3 runs=$4 jobs=$5
work=runs/fuzz/$name
mkdir -p "$work"
start=$(date +%s)
pids=()
for ((j = 0; j < jobs; ++j)); do
  UBSAN_OPTIONS=print_stacktrace=1 "$fast/bin/fuzz_$name" "$work" "tests/fuzz/corpus/$name" -runs=$(( (runs + jobs - 1) / jobs )) \
    -seed=$((j + 1)) -reload=60 -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 \
    -artifact_prefix="runs/fuzz/crash-$name-" >"runs/fuzz/$name.long$j.log" 2>&1 &
  pids+=($!)
done
rc=0
for p in "${pids[@]}"; do wait "$p" || rc=$?; done
execs=0
for ((j = 0; j < jobs; ++j)); do
  n=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "runs/fuzz/$name.long$j.log" | grep -o '[0-9]*$')
  execs=$((execs + ${n:-0}))
done
fuzz_s=$(( $(date +%s) - start ))
echo "fuzz_$name: $execs execs in $fuzz_s s on $jobs processes (fast build), exit $rc"
if [ $rc -ne 0 ]; then
  for ((j = 0; j < jobs; ++j)); do tail -30 "runs/fuzz/$name.long$j.log"; done
  exit $rc
fi
# The replay: -runs=0 executes the corpora once and stops.
ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
  "$asan/bin/fuzz_$name" "$work" "tests/fuzz/corpus/$name" -runs=0 -rss_limit_mb=2048 -timeout=10 \
  -artifact_prefix="runs/fuzz/crash-$name-" >"runs/fuzz/$name.replay.log" 2>&1
rc=$?
replayed=$(( $(ls "$work" | wc -l) + $(ls "tests/fuzz/corpus/$name" | wc -l) ))
echo "fuzz_$name: replayed $replayed corpus inputs under ASan + UBSan, exit $rc (log runs/fuzz/$name.replay.log)"
[ $rc -eq 0 ] || tail -40 "runs/fuzz/$name.replay.log"
exit $rc
