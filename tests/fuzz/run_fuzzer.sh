#!/usr/bin/env bash
# run_fuzzer.sh NAME FUZZER WORK_DIR RUNS DICT|- SEED_DIR...
# One libFuzzer run as a ctest test (label fuzz): RUNS inputs from the seed directories
# (read only; new inputs go to WORK_DIR/corpus), fixed seed (LEGD_FUZZ_SEED, default 1)
# so CI runs are reproducible. A crash, a leak, a sanitizer report or a timeout fails the
# test; the input that caused it is kept in WORK_DIR/artifacts and the command that
# reproduces it is printed. Ends with FIGURE lines: inputs run, corpus size, seconds.
# LEGD_FUZZ_RUNS overrides RUNS (e.g. LEGD_FUZZ_RUNS=-1 with LEGD_FUZZ_SECONDS=600 for a
# long run); LEGD_FUZZ_SECONDS adds -max_total_time.
set -euo pipefail
name=$1 fuzzer=$2 work=$3 runs=${LEGD_FUZZ_RUNS:-$4} dict=$5
shift 5
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
args=(-runs="$runs" -seed="${LEGD_FUZZ_SEED:-1}" -artifact_prefix="$work/artifacts/"
      -timeout=20 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1)
[ "$dict" != "-" ] && args+=(-dict="$dict")
[ -n "${LEGD_FUZZ_SECONDS:-}" ] && args+=(-max_total_time="$LEGD_FUZZ_SECONDS")
start=$(date +%s.%N)
status=0
TMPDIR="$work" "$fuzzer" "${args[@]}" "$work/corpus" "$@" >"$work/log" 2>&1 || status=$?
end=$(date +%s.%N)
inputs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -1)
if [ "$status" -ne 0 ]; then
  tail -n 60 "$work/log"
  echo "fuzz $name: FAILED (exit $status) after ${inputs:-?} inputs; the whole log: $work/log"
  for a in "$work"/artifacts/*; do
    [ -e "$a" ] && echo "fuzz $name: input kept in $a; reproduce: $fuzzer $a"
  done
  exit 1
fi
corpus=$(find "$work/corpus" "$@" -maxdepth 1 -type f | wc -l)
grep -E '^(INFO: Seed|INFO: Loaded|#[0-9]+ *DONE)' "$work/log" || true
echo "FIGURE fuzz.$name.inputs ${inputs:-0} inputs"
echo "FIGURE fuzz.$name.corpus $corpus files"
echo "FIGURE fuzz.$name.seconds $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s"
