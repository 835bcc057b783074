#!/usr/bin/env bash
# shellcheck disable=SC2016  # $-words in single quotes are meant for the inner shell
# Test of tools/vcan-run: the command's exact exit status (3), its stdout and stderr,
# its arguments, working directory and environment (quoting included) all come back
# from wherever it ran (network namespace or user-mode Linux).
# Usage: vcan_run_test.sh path/to/vcan-run [native]
#   native: run the check through a second vcan-run forced to native mode inside the
#   first (where the host kernel has no vcan, the first one is a UML guest, whose kernel
#   does): covers the network-namespace path on any machine.
set -u
vcan_run=$1
wrap=("$vcan_run" -n 1 --)
expected_mode=
if [ "${2-}" = native ]; then
  wrap=("$vcan_run" -n 1 -- env LEGD_VCAN_MODE=native "$vcan_run" -n 1 --)
  expected_mode='native'
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/vcan-run-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir "$work/a dir"
cd "$work/a dir" || exit 1

export LEGD_VCAN_TEST_VALUE="spaces  and 'single' \"double\" \$dollar \\back
newline"
# The guest prints what it got; the command fails with 3 after printing.
"${wrap[@]}" sh -c '
  printf "arg=[%s]\n" "$@"
  printf "value=[%s]\n" "$LEGD_VCAN_TEST_VALUE"
  printf "cwd=[%s]\n" "$(pwd)"
  echo "to stderr" >&2
  exit 3' sh "one arg" "it's" '$HOME' >"$work/out" 2>"$work/err"
status=$?

failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
[ "$status" -eq 3 ] || fail "exit status $status, expected 3"
expected_out=$(printf 'arg=[%s]\n' "one arg" "it's" '$HOME'
               printf 'value=[%s]\n' "$LEGD_VCAN_TEST_VALUE"
               printf 'cwd=[%s]\n' "$work/a dir")
[ "$(cat "$work/out")" = "$expected_out" ] || fail "stdout differs; expected:
$expected_out"
grep -qx 'to stderr' "$work/err" || fail "the command's stderr is missing"
grep -q "^vcan-run: mode: $expected_mode" "$work/err" ||
  fail "no 'vcan-run: mode: $expected_mode' line on stderr"

echo "--- stdout"; cat "$work/out"; echo "--- stderr"; cat "$work/err"
[ "$failures" -eq 0 ] && echo "PASS: status 3, output, arguments, cwd and environment carried"
[ "$failures" -eq 0 ]
