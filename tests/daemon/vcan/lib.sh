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
#   same_commands RECORDED REPLAYED NAME MIN
#                              the daemon's command frames (ids 0x080..0x0FF) of two candump
#                              logs, per interface and in order, are the same (at least MIN
#                              of them); FIGURE NAME.commands_recorded/_replayed/_identical.
#                              Per interface: how a recorder interleaves its sockets varies.
commands_of() { awk '{ split($3, f, "#"); if (f[1] ~ /^0[89A-F]/) print $2, $3 }' "$1" | sort -s -k1,1; }
same_commands() {
  local a b n1 n2
  a=$(mktemp) b=$(mktemp)
  commands_of "$1" >"$a"
  commands_of "$2" >"$b"
  n1=$(wc -l <"$a")
  n2=$(wc -l <"$b")
  echo "FIGURE $3.commands_recorded $n1 count"
  echo "FIGURE $3.commands_replayed $n2 count"
  [ "$n1" -ge "$4" ] || { rm -f "$a" "$b"; fail "only $n1 command frames in $1"; }
  if ! diff -q "$a" "$b" >/dev/null; then
    diff "$a" "$b" | head -20 >&2
    rm -f "$a" "$b"
    fail "the replayed run sent other commands"
  fi
  rm -f "$a" "$b"
  echo "FIGURE $3.commands_identical 1 bool"
}
