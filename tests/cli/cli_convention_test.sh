#!/usr/bin/env bash
# The command-line convention (docs/cli.md) on every program: --help on stdout with exit
# 0 (starting "Usage: ", with "Options:" and "Exit status:"), --version as one line
# "PROGRAM (legd) VERSION" with exit 0, an unknown option refused with exit 2 ("PROGRAM:
# error: ..." on stderr, nothing on stdout), and each bad number of programs.txt refused
# with exit 2 naming the option. Nothing here needs CAN, LCM or a config.
#   cli_convention_test.sh PROGRAMS_TXT PATHS   (PATHS: lines "NAME PATH", from CMake)
set -uo pipefail
cases=$1
paths=$2
failures=0
checks=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

declare -A path
while read -r name file; do path[$name]=$file; done <"$paths"

# run PROGRAM ARGS...: fills $rc, $out, $err (output kept to 4000 bytes for messages)
run() {
  local prog=$1
  shift
  timeout 20 "${path[$prog]}" "$@" >"$tmp/out" 2>"$tmp/err" </dev/null
  rc=$?
  out=$(<"$tmp/out")
  err=$(<"$tmp/err")
  out=${out:0:4000}
  err=${err:0:4000}
}

names=$(grep -v '^#' "$cases" | grep -v '^[[:space:]]*$' | cut -d'|' -f1 | tr -d ' ' | awk '!seen[$0]++')
for prog in $names; do
  if [ -z "${path[$prog]:-}" ]; then
    echo "skip: $prog is not built here"
    continue
  fi
  checks=$((checks + 3))
  run "$prog" --help
  if [ "$rc" -ne 0 ]; then fail "$prog --help exited $rc: $err"
  elif [[ $out != "Usage: "* ]]; then fail "$prog --help does not start with 'Usage: ': ${out:0:200}"
  elif [[ $out != *"Options:"* || $out != *"Exit status:"* ]]; then fail "$prog --help lacks Options: or Exit status:"
  elif [ -n "$err" ]; then fail "$prog --help wrote on stderr: $err"
  fi
  run "$prog" --version
  if [ "$rc" -ne 0 ]; then fail "$prog --version exited $rc: $err"
  elif ! [[ $out =~ ^$prog\ \(legd\)\ [0-9]+\.[0-9]+\.[0-9]+$ ]]; then fail "$prog --version printed '$out'"
  fi
  run "$prog" --no-such-option
  if [ "$rc" -ne 2 ]; then fail "$prog --no-such-option exited $rc (want 2): $err"
  elif [ -n "$out" ]; then fail "$prog --no-such-option wrote on stdout: $out"
  elif [[ $err != "$prog: error: "* ]]; then fail "$prog --no-such-option: stderr does not start with '$prog: error: ': $err"
  fi
done

while IFS='|' read -r prog expect args; do
  prog=${prog//[[:space:]]/}
  [[ -z $prog || $prog == \#* ]] && continue
  expect=${expect#"${expect%%[![:space:]]*}"}
  expect=${expect%"${expect##*[![:space:]]}"}
  args=${args//@FILE@/$cases}
  [ -n "${args// /}" ] || continue
  [ -n "${path[$prog]:-}" ] || continue
  checks=$((checks + 1))
  # shellcheck disable=SC2086  # the arguments are words
  run "$prog" $args
  if [ "$rc" -ne 2 ]; then fail "$prog $args exited $rc (want 2): $err"
  elif [ -n "$out" ]; then fail "$prog $args wrote on stdout: ${out:0:200}"
  elif [[ $err != *"$expect"* ]]; then fail "$prog $args: stderr does not name '$expect': $err"
  else echo "ok: $prog $args -> 2: ${err%%$'\n'*}"
  fi
done <"$cases"

# legd as root without --allow-root: a refusal (1, a failure, not a usage error) that says
# what to do instead, before it opens anything (docs/cli.md, "The daemon and root").
if [ "$(id -u)" -eq 0 ] && [ -n "${path[legd]:-}" ]; then
  checks=$((checks + 1))
  run legd --duration 1
  if [ "$rc" -ne 1 ]; then fail "legd as root without --allow-root exited $rc (want 1): $err"
  elif [[ $err != "legd: error: refusing to run as root"*"--allow-root"* ]]; then fail "legd as root: $err"
  else echo "ok: legd as root without --allow-root -> 1: ${err:0:60}..."
  fi
fi

echo "FIGURE cli.programs $(echo "$names" | wc -w) count"
echo "FIGURE cli.checks $checks count"
echo "FIGURE cli.failures $failures count"
[ "$failures" -eq 0 ] && [ "$checks" -gt 0 ]
