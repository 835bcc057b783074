#!/usr/bin/env bash
# tools/vcan-run streams the command's output: a line written early arrives while the
# command still runs (user-mode Linux used to hand everything over when the guest ended),
# and stdout, stderr and the exit status still come back whole. A background process the
# command leaves behind (it holds the output) does not keep vcan-run waiting.
#   vcan_run_stream_test.sh VCAN_RUN
set -uo pipefail
vcan_run=$1
fail() { echo "vcan_run_stream_test: FAIL: $*" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The command leaves a process behind, prints, waits 8 s, prints again; the host stamps
# each line as it arrives.
start=$SECONDS
"$vcan_run" --timeout 120 -- sh -c 'sleep 600 & echo first; echo to-stderr >&2; sleep 8; echo second; exit 3' \
  2>"$work/err" | while IFS= read -r line; do printf '%s %s\n' "$(date +%s.%N)" "$line"; done >"$work/out"
rc=${PIPESTATUS[0]}  # 124 if the process left behind held it until --timeout
cat "$work/out"
[ "$rc" -eq 3 ] || fail "exit status $rc, want 3"
grep -q ' first$' "$work/out" && grep -q ' second$' "$work/out" || fail "lines missing"
grep -q '^to-stderr$' "$work/err" || fail "stderr missing: $(cat "$work/err")"
gap=$(awk '$2 == "first" { a = $1 } $2 == "second" { b = $1 } END { printf "%.1f", b - a }' "$work/out")
echo "FIGURE vcan_run.stream.first_to_second $gap s"
# 8 s apart in the command; at the end of the guest both would arrive together.
awk -v g="$gap" 'BEGIN { exit !(g >= 4) }' || fail "the first line came only $gap s before the second: not streamed"
[ $((SECONDS - start)) -lt 100 ] || fail "the process left behind kept vcan-run waiting"
echo "vcan_run_stream_test: PASS: the first line arrived $gap s before the second; a process left behind does not hold vcan-run"
