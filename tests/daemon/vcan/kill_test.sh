#!/usr/bin/env bash
# Issue 15 item 4 over vcan, with the real binaries, inside tools/vcan-run -n 4: the daemon
# stopped (SIGSTOP) and killed (SIGKILL) while standing in CONTROL.
#   1. SIGSTOP: the drives go to their timeout behaviour (damping, "watchdog tripped")
#      within the watchdog's time and stay there; after SIGCONT the daemon's commands are
#      refused (not armed), it goes to DAMPING saying why, and only a STAND_UP (which
#      re-arms) brings the robot back to CONTROL.
#   2. SIGKILL: the same timeout behaviour; a restarted daemon comes up in IDLE and brings
#      the robot back only through DAMPING and STAND_UP, never sending an active command to
#      a drive that is not armed (legd-sim's not_armed count stays 0).
# Inside user-mode Linux legd-sim runs in lock step: its drives' clock is the SYNC ticks,
# so a dead host also stops it. legd-test-dead-host (dead_host.cpp) plays the time that
# goes on for the drives: SYNCs of new ticks with no commands, checking every drive's
# replies. The watchdog's time is drives.watchdog_timeout_ms in periods (periods_in: 20 ms
# at 400 Hz, 8 periods; the drive holds the last command through 7 silent periods and
# damps in the 8th, so its reply to the 8th SYNC is the latest allowed). Functional checks
# only (no wall-clock timing in UML).
#   kill_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'kill -CONT $(jobs -p) 2>/dev/null; kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
test_name=kill_test
source "$(dirname "$0")/lib.sh"
ctl() { "$build/tools/lcm/legd-ctl" "$@"; }
step() { echo "kill_test: $(date +%T) $*" >&2; }
# Waits with builtins only (lib.sh's wait_for starts grep and sleep per try, and a process
# start costs seconds inside user-mode Linux: its 60 s became many minutes).
mkfifo "$work/never"
exec 9<>"$work/never"
nap() { read -r -t "$1" -u 9 _ || true; }
# has FILE PATTERN [FROM_LINE]: FILE has a line matching the glob *PATTERN*, from line FROM_LINE on
has() {
  local -a lines
  mapfile -t -s "$((${3:-1} - 1))" lines <"$1" 2>/dev/null || return 1
  local l
  for l in "${lines[@]}"; do [[ $l == *$2* ]] && return 0; done
  return 1
}
# wait_has FILE PATTERN SECONDS [FROM_LINE]
wait_has() {
  local end=$((SECONDS + $3))
  while ((SECONDS < end)); do has "$1" "$2" "${4:-1}" && return 0; nap 0.2; done
  tail -n 30 "$1" >&2
  fail "no '$2' in $1 within $3 s"
}
lines_of() { local -a l; mapfile -t l <"$1"; echo "${#l[@]}"; }

cfg=$work/legd.yaml
sed -e "s|urdf: robot/anymal_b.urdf|urdf: $src/config/robot/anymal_b.urdf|" \
    -e "s|config: \.\./controllers|config: $src/controllers|" \
    -e "s|max_age_ms: 500 |max_age_ms: 5000 |" "$src/config/legd.yaml" >"$cfg"
# Requests may be 5 s old (slow request delivery inside user-mode Linux, as in
# safety_test.sh). The stand-up keeps its 3 s: after one of 0.5 s the controller's first
# ticks in CONTROL moved a joint over its velocity limit (15 rad/s; DAMPING), and the
# daemon must be standing in CONTROL when it is stopped.
grep -q 'max_age_ms: 5000' "$cfg" || fail "config edit"
wd_ms=$(awk '$1 == "watchdog_timeout_ms:" { print $2; exit }' "$cfg")
rate=$(awk '$1 == "rate_hz:" { print $2; exit }' "$cfg")
[ -n "$wd_ms" ] && [ -n "$rate" ] || fail "no drives.watchdog_timeout_ms or loop.rate_hz in $cfg"
periods=$(awk -v ms="$wd_ms" -v hz="$rate" 'BEGIN { p = ms * hz / 1000; n = int(p); if (n < p) n++; print n }')
within=$periods
echo "kill_test: watchdog ${wd_ms} ms at ${rate} Hz: $periods periods; every drive damped by SYNC $within"
printf '40 damping\n60 stand_up\n' >"$work/stand.requests"
legd_args=(--allow-root --config "$cfg" --iface-prefix vcan --development-run --lockstep 500
           --plugin "$build/controllers/impedance_qp/libimpedance_qp.so")

start_sim() {
  "$build/tools/sim_can/legd-sim" --config "$cfg" --iface-prefix vcan --start lying >"$work/sim$1.out" 2>"$work/sim$1.err" &
  sim=$!
  wait_has "$work/sim$1.err" "legd-sim: ready" 120
}
stop_sim() {
  kill -INT "$sim"; wait "$sim"
  not_armed=$(awk '$2 == "sim_can.commands_rejected.not_armed" { print $3 }' "$work/sim$1.out")
  [ -n "$not_armed" ] || fail "legd-sim printed no not_armed count"
}
dead_host() {  # $1: label
  "$build/tests/daemon/vcan/legd-test-dead-host" "$cfg" vcan 100 "$within" >"$work/dead_$1.out" 2>&1 ||
    { cat "$work/dead_$1.out" >&2; fail "$1: the drives did not go to and stay in their timeout behaviour"; }
  local at
  at=$(awk '$2 == "dead_host.last_drive_tripped_at" { print $3 }' "$work/dead_$1.out")
  echo "FIGURE kill.$1.syncs_to_drive_timeout $at syncs"
  echo "FIGURE kill.$1.ms_to_drive_timeout $(awk -v n="$at" -v hz="$rate" 'BEGIN { printf "%.1f", n * 1000 / hz }') ms"
}
# The state changes legd logged ("X -> Y"), in order, from line $2 of file $1 on.
transitions() { tail -n "+$2" "$1" | grep -aoE '(IDLE|DAMPING|STAND_UP|CONTROL|SIT_DOWN|ESTOP) -> (IDLE|DAMPING|STAND_UP|CONTROL|SIT_DOWN|ESTOP)'; }
# Standing: CONTROL reached and still CONTROL a moment later (no fault since).
standing() {  # $1: legd's log, $2: ctl's output file, $3: label
  ctl --wait-mode control --timeout 300 stand >"$2" 2>&1 || { cat "$2" "$1" >&2; fail "$3: never reached CONTROL"; }
  nap 1
  [[ $(transitions "$1" 1 | tail -n 1) == *"-> CONTROL" ]] || { tail -n 5 "$1" >&2; fail "$3: left CONTROL by itself"; }
}

# ---------------------------------------------------------------- 1. SIGSTOP ----------
step "run 1: SIGSTOP while standing"
start_sim 1
"$build/daemon/app/legd" "${legd_args[@]}" --requests "$work/stand.requests" >"$work/legd1.out" 2>"$work/legd1.err" &
legd=$!
standing "$work/legd1.err" "$work/ctl1.out" "run 1"
kill -STOP "$legd"
step "legd stopped; the drives' time goes on"
dead_host stop
mark=$(($(lines_of "$work/legd1.err") + 1))
kill -CONT "$legd"
step "legd continued"
# Its next commands reach drives that are not armed: refused; the daemon sees "not armed"
# (or first another consequence of the stop) and damps.
wait_has "$work/legd1.err" "CONTROL -> DAMPING" 120 "$mark"
nap 2  # more ticks of the resumed daemon: it stays damping, no way back by itself
after_cont=$(transitions "$work/legd1.err" "$mark" | tr '\n' ' ')
echo "kill_test: after SIGCONT: $after_cont ($(tail -n "+$mark" "$work/legd1.err" | grep -a -m1 'fault:' | sed 's/.*fault: //'))"
[[ $after_cont == "CONTROL -> DAMPING " ]] || fail "after SIGCONT the daemon went '$after_cont', not 'CONTROL -> DAMPING' alone"
mark=$(($(lines_of "$work/legd1.err") + 1))
ctl --wait-mode control --timeout 300 stand >"$work/ctl2.out" 2>&1 || { cat "$work/ctl2.out" >&2; fail "run 1: no CONTROL after STAND_UP"; }
back=$(transitions "$work/legd1.err" "$mark" | tr '\n' ' ')
echo "kill_test: back: $back"
[[ $back == "DAMPING -> STAND_UP STAND_UP -> CONTROL " ]] || fail "run 1: back to CONTROL through '$back'"
kill -TERM "$legd"; wait "$legd"
stop_sim 1
echo "FIGURE kill.stop.commands_refused_not_armed $not_armed count"
[ "$not_armed" -gt 0 ] || fail "run 1: no command of the resumed daemon was refused as not armed"

# ---------------------------------------------------------------- 2. SIGKILL ----------
step "run 2: SIGKILL while standing, then a restart"
start_sim 2
"$build/daemon/app/legd" "${legd_args[@]}" --requests "$work/stand.requests" >"$work/legd2.out" 2>"$work/legd2.err" &
legd=$!
standing "$work/legd2.err" "$work/ctl3.out" "run 2"
kill -KILL "$legd"; wait "$legd" 2>/dev/null
step "legd killed"
dead_host kill
step "legd restarted"
"$build/daemon/app/legd" "${legd_args[@]}" >"$work/legd3.out" 2>"$work/legd3.err" &
legd=$!
wait_has "$work/legd3.err" "running at" 120
nap 2  # the restarted daemon idles: IDLE, nothing moves
[ -z "$(transitions "$work/legd3.err" 1)" ] || fail "the restarted daemon left IDLE by itself: $(transitions "$work/legd3.err" 1 | tr '\n' ' ')"
ctl --wait-mode damping --timeout 120 damp >/dev/null 2>&1 || fail "run 2: no DAMPING"
ctl --wait-mode control --timeout 300 stand >"$work/ctl4.out" 2>&1 || { cat "$work/ctl4.out" "$work/legd3.err" >&2; fail "run 2: the restarted daemon did not reach CONTROL"; }
path=$(transitions "$work/legd3.err" 1 | tr '\n' ' ')
echo "kill_test: restarted: $path"
[[ $path == "IDLE -> DAMPING DAMPING -> STAND_UP STAND_UP -> CONTROL " ]] || fail "the restarted daemon went '$path'"
kill -TERM "$legd"; wait "$legd"
stop_sim 2
echo "FIGURE kill.restart.commands_refused_not_armed $not_armed count"
[ "$not_armed" = 0 ] || fail "the restarted daemon sent $not_armed active commands to drives not armed"
echo "kill_test: PASS"
