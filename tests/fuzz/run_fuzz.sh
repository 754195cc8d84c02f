#!/usr/bin/env bash
# One short fuzz run: TARGET RUNS CORPUS WORKDIR. New inputs go to WORKDIR/new (the checked-in
# CORPUS is only read); a crash, leak or hang leaves WORKDIR/crash-* (leak-*, timeout-*) and fails
# the test. The per-input limit is 10 s of wall time here (libFuzzer's timeout is wall-clock, and a
# busy machine made a 0.1 s input take over 1 s); tests/fuzz/fuzz_bench.sh keeps the 1 s goal.
set -euo pipefail
target="$1" runs="$2" corpus="$3" work="$4"
rm -rf "$work"
mkdir -p "$work/new"
start=$(date +%s.%N)
set +e
"$target" -runs="$runs" -timeout=10 -rss_limit_mb=2048 -max_len=32768 -seed=1 -print_final_stats=1 \
  -artifact_prefix="$work/" "$work/new" "$corpus" > "$work/log.txt" 2>&1
rc=$?
set -e
end=$(date +%s.%N)
tail -n 25 "$work/log.txt"
echo "fuzz: $(basename "$target"): exit $rc, $(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.1f", b-a}') s wall"
exit $rc
