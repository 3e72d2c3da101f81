#!/usr/bin/env bash
# Runs one libFuzzer target for a set time (or until -runs=N) from its seed corpus and what
# earlier runs added to runs/fuzz/NAME/; prints the exec count.
# Usage: scripts/run_fuzz.sh BUILD_DIR NAME SECONDS [extra libFuzzer flags]
# Exit status: libFuzzer's (non-zero when it found a crash, a leak-free OOM over 2 GB or a
# 10 s input; the input is saved as runs/fuzz/crash-NAME-*).
set -uo pipefail
build=$1 name=$2 seconds=$3
shift 3
work=runs/fuzz/$name
mkdir -p "$work"
log=runs/fuzz/$name.log
start=$(date +%s)
ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1 \
  "$build/bin/fuzz_$name" "$work" "tests/fuzz/corpus/$name" -max_total_time="$seconds" -rss_limit_mb=2048 \
  -timeout=10 -print_final_stats=1 -artifact_prefix="runs/fuzz/crash-$name-" "$@" >"$log" 2>&1
rc=$?
elapsed=$(( $(date +%s) - start ))
execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$')
echo "fuzz_$name: ${execs:-?} execs in ${elapsed} s (${rate:-?}/s), exit $rc (log $log)"
[ $rc -eq 0 ] || tail -40 "$log"
exit $rc
