#!/usr/bin/env bash
# Tests of tools/netns-run: what the namespace holds, exit status and arguments passed
# through unchanged, nesting, and a clear error when no namespace can be made.
#   tests/lcmtypes/netns_run_test.sh [path/to/netns-run]
# shellcheck disable=SC2016  # single-quoted $... is meant literally throughout
set -uo pipefail

here=$(cd "$(dirname "$0")" && pwd)
netns_run=${1:-$here/../../tools/netns-run}
PATH=$PATH:/usr/sbin:/sbin
failures=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

pass() { printf 'ok    %s\n' "$1"; }
fail() {
  printf 'FAIL  %s\n' "$1"
  [ $# -gt 1 ] && printf '      %s\n' "${@:2}"
  failures=$((failures + 1))
}
# check NAME COMMAND...: pass if the command succeeds
check() { local name=$1; shift; if "$@"; then pass "$name"; else fail "$name"; fi; }
# Words of stdin on one line, single-spaced (ip pads its output with spaces).
words() { tr -s ' \n' '  ' | sed 's/^ //; s/ $//'; }
# expect_eq NAME EXPECTED ACTUAL
expect_eq() {
  if [ "$2" = "$3" ]; then pass "$1"; else fail "$1" "expected: $2" "actual:   $3"; fi
}

# ---- what the namespace holds ----
links=$("$netns_run" -- ip -o link show | awk -F': ' '{print $2}' | words)
expect_eq "only lo inside" "lo" "$links"

flags=$("$netns_run" -- ip -o link show dev lo)
case $flags in
  *'<LOOPBACK,MULTICAST,UP,LOWER_UP>'*) pass "lo is up with multicast on" ;;
  *) fail "lo is up with multicast on" "$flags" ;;
esac

routes=$("$netns_run" -- ip route show | words)
expect_eq "only a route for LCM's group, on lo" "239.255.76.0/24 dev lo scope link" "$routes"

# Needs a virtual link type the kernel offers (veth here; dummy elsewhere); skipped if none.
host_links=$(ip -o link show | wc -l)
inside=$("$netns_run" -- sh -c '{ ip link add nrt0 type veth peer name nrt1 ||
  ip link add nrt0 type dummy; } 2>/dev/null && ip -o link show | wc -l')
if [ -n "$inside" ]; then
  check "a link can be added inside" test "$inside" -gt 1
  expect_eq "links added inside do not appear outside" "$host_links" "$(ip -o link show | wc -l)"
  ip link del nrt0 2>/dev/null  # only if it leaked
else
  printf 'skip  links added inside do not appear outside (no veth or dummy links here)\n'
fi

# ---- exit status and arguments ----
for status in 0 1 3 42 255; do
  "$netns_run" -- sh -c "exit $status"
  expect_eq "exit status $status passed through" "$status" "$?"
done

{ "$netns_run" -- sh -c 'kill -TERM $$'; } 2>/dev/null
expect_eq "death by SIGTERM passed through" 143 "$?"

out=$("$netns_run" -- printf '[%s]' 'a b' '' '$HOME' '*' '-- x')
expect_eq "arguments arrive verbatim" '[a b][][$HOME][*][-- x]' "$out"

out=$("$netns_run" printf '%s' no-dashes)
expect_eq "'--' is optional" no-dashes "$out"

out=$(echo piped | "$netns_run" -- cat)
expect_eq "stdin passed through" piped "$out"

out=$(cd "$tmp" && "$netns_run" -- pwd)
expect_eq "working directory kept" "$tmp" "$out"

out=$(NETNS_TEST_VAR=kept "$netns_run" -- sh -c 'echo "$NETNS_TEST_VAR"')
expect_eq "environment kept" kept "$out"

"$netns_run" -- /nonexistent/command 2>/dev/null
expect_eq "missing command: 127" 127 "$?"

# ---- nesting: netns-run inside netns-run, and inside another unshared namespace ----
links=$("$netns_run" -- "$netns_run" -- ip -o link show | awk -F': ' '{print $2}' | words)
expect_eq "nested: only lo" "lo" "$links"
"$netns_run" -- "$netns_run" -- sh -c 'exit 7'
expect_eq "nested: exit status" 7 "$?"
routes=$("$netns_run" -- "$netns_run" -- ip route show | words)
expect_eq "nested: route" "239.255.76.0/24 dev lo scope link" "$routes"
if unshare --net --mount --pid --fork true 2>/dev/null; then
  out=$(unshare --net --mount --pid --fork -- "$netns_run" -- sh -c 'ip route show; exit 5')
  status=$?
  out=$(echo "$out" | words)
  expect_eq "inside other namespaces (net, mount, pid): exit status" 5 "$status"
  expect_eq "inside other namespaces (net, mount, pid): route" \
    "239.255.76.0/24 dev lo scope link" "$out"
fi

# ---- usage errors: 125 and a message ----
"$netns_run" >/dev/null 2>"$tmp/err"
expect_eq "no command: 125" 125 "$?"
check "no command: message" grep -q "no command given" "$tmp/err"

"$netns_run" --bogus true >/dev/null 2>"$tmp/err"
expect_eq "unknown option: 125" 125 "$?"

# ---- unshare not permitted: a clear error, 125, and the command never runs ----
mkdir -p "$tmp/bin"
cat >"$tmp/bin/unshare" <<'EOF'
#!/bin/sh
echo "unshare: unshare failed: Operation not permitted" >&2
exit 1
EOF
chmod +x "$tmp/bin/unshare"
PATH=$tmp/bin:$PATH "$netns_run" -- touch "$tmp/ran" 2>"$tmp/err"
expect_eq "unshare refused: 125" 125 "$?"
check "unshare refused: command not run" test ! -e "$tmp/ran"
cause="cannot create a private network namespace (unshare: unshare failed: Operation not permitted)"
if grep -qF "$cause" "$tmp/err" &&
   grep -q "needs root or CAP_SYS_ADMIN" "$tmp/err"; then
  pass "unshare refused: message names the cause and the fix"
else
  fail "unshare refused: message names the cause and the fix" "$(cat "$tmp/err")"
fi

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
