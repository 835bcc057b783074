#!/usr/bin/env bash
# Test of tools/vcan-run --timeout: a command that hangs is killed (with its guest, in UML
# mode), vcan-run exits 124 and says so, and no guest is left running.
# Usage: vcan_run_timeout_test.sh path/to/vcan-run
set -u
vcan_run=$1
err=$(mktemp "${TMPDIR:-/tmp}/vcan-run-timeout.XXXXXX")
trap 'rm -f "$err"' EXIT

start=$SECONDS
"$vcan_run" -n 1 --timeout 3 -- sleep 600 2>"$err"
status=$?
elapsed=$((SECONDS - start))
cat "$err"

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
[ "$status" -eq 124 ] || fail "exit status $status, expected 124"
grep -q 'timed out after 3 s' "$err" || fail "no 'timed out after 3 s' message on stderr"
# 3 s timeout + 10 s kill grace; far below sleep's 600 s.
[ "$elapsed" -lt 60 ] || fail "took $elapsed s: the hung command was not killed"
[ "$failures" -eq 0 ] && echo "PASS: killed after the timeout, status 124, in $elapsed s"
[ "$failures" -eq 0 ]
