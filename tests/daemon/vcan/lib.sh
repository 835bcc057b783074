# Shared by the daemon's vcan test scripts: `source` it after setting `test_name`.
#   fail MESSAGE...            print "<test_name>: FAIL: ..." and exit 1
#   wait_for FILE PATTERN [S]  wait up to S seconds (default 10) until FILE has PATTERN
#                              (a grep pattern); otherwise show FILE's tail and fail
fail() { echo "${test_name:-test}: FAIL: $*" >&2; exit 1; }
wait_for() {
  local tries=$((${3:-10} * 20))
  for _ in $(seq "$tries"); do grep -q -- "$2" "$1" 2>/dev/null && return 0; sleep 0.05; done
  tail -n 30 "$1" >&2
  fail "no '$2' in $1 within ${3:-10} s"
}
