#!/usr/bin/env bash
# Issue 14 over vcan, with the real binaries, inside tools/vcan-run -n 4 (user-mode Linux
# where the kernel has no CAN): what needs the kernel's CAN path or a real process.
#   1. The watchdog means "the loop is alive": a fake systemd (NOTIFY_SOCKET,
#      WATCHDOG_USEC=400000) counts WATCHDOG=1 while legd's stderr is a full pipe nobody
#      reads and LEGD_MODE is flooded with garbage; the pets and the telemetry go on.
#   2. Bus-off on vcan2: an error frame through the kernel (cansend, received through the
#      daemon's CAN_RAW_ERR_FILTER): DAMPING, bus 2 named; a restart frame clears it.
#   3. ENOBUFS on vcan3 (tc qdisc pfifo limit 0: the interface's queue takes nothing):
#      counted as not sent, three ticks in a row: DAMPING, bus 3 named; qdisc removed:
#      cleared.
#   4. A plugin whose update hangs (test plugin misbehave, mode 3): DAMPING in that tick,
#      every command after it damping, the fault named; SIGTERM ends legd within 5 s
#      (the unit's TimeoutStopSec), exit status 1, saying why.
#   5. In a second run: ESTOP latched (STAND_UP refused with the reason, CLEAR_ESTOP to
#      DAMPING), then a plugin that segfaults (mode 2): as for the hang.
# The daemon runs --lockstep (paced by legd-sim) with a 0.5 s stand-up; functional checks
# only (timing inside user-mode Linux says nothing).
#   safety_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
test_name=safety_test
source "$(dirname "$0")/lib.sh"
ctl() { "$build/tools/lcm/legd-ctl" "$@"; }
tune() { "$build/tools/lcm/legd-tune" --timeout 30 "$@"; }
plugin=$build/tests/daemon/app/libtest_plugin_misbehave.so

cfg=$work/legd.yaml
sed -e "s|urdf: robot/anymal_b.urdf|urdf: $src/config/robot/anymal_b.urdf|" \
    -e "s|config: \.\./controllers|config: $src/controllers|" \
    -e "s|stand_up_duration: 3.0|stand_up_duration: 0.5|" \
    -e "s|max_age_ms: 500 |max_age_ms: 5000 |" \
    -e "s|torque_rate_limit: 12000.0|torque_rate_limit: 100000.0|" "$src/config/legd.yaml" >"$cfg"
# A short stand-up; requests may be 5 s old (inside user-mode Linux on a loaded machine a
# request took 1.75 s to arrive, and legd-tune's retries were all stale at 0.5 s); a wide
# torque rate limit (misbehave's stiff hold, kp 200, after the 0.5 s stand-up and with
# replies late in user-mode Linux, stepped over 30 Nm in a tick: not what this test is about).
grep -q 'stand_up_duration: 0.5' "$cfg" && grep -q 'max_age_ms: 5000' "$cfg" &&
  grep -q 'torque_rate_limit: 100000.0' "$cfg" || fail "config edit"
printf '40 damping\n60 stand_up\n' >"$work/stand.requests"

helper=$build/tests/daemon/vcan/legd-test-safety-helper  # fake systemd, LCM flood
pets() { cat "$work/pets" 2>/dev/null || echo 0; }
step() { echo "safety_test: $(date +%T) $*" >&2; }
mode_now() {  # the daemon's mode as robot_state_t says, e.g. "1 (DAMPING)"
  "$build/tools/lcm/legd-spy" --channel LEGD_STATE --print LEGD_STATE --once --duration 10 2>/dev/null |
    awk '$1 == "daemon_mode:" && !done { $1 = ""; print; done = 1 }'
}
tick_now() {
  "$build/tools/lcm/legd-spy" --channel LEGD_STATE --print LEGD_STATE --once --duration 10 2>/dev/null |
    awk '$1 == "tick:" && !done { print $2; done = 1 }'
}
start_sim() {
  "$build/tools/sim_can/legd-sim" --config "$cfg" --iface-prefix vcan --start lying >"$work/sim$1.out" 2>"$work/sim$1.err" &
  sim=$!
  wait_for "$work/sim$1.err" "legd-sim: ready"
}
# SIGTERM, then wait for legd's exit (builtins only: a process start inside user-mode
# Linux costs seconds, which would be measured too; a legd that ignored SIGTERM would hang
# the test until vcan-run's timeout, a failure). Sets rc; prints the time from SIGTERM to
# exit (user-mode Linux's, not a robot's: reported, and compared with the unit's
# TimeoutStopSec=5 as the functional bound it is there).
sigterm_and_wait() {
  local t0=$EPOCHREALTIME
  kill -TERM "$legd"
  wait "$legd"
  rc=$?
  local t1=$EPOCHREALTIME
  local s
  s=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
  awk -v s="$s" 'BEGIN { exit !(s < 5) }' || fail "legd took $s s to end on SIGTERM ($1 plugin), over TimeoutStopSec=5"
  echo "FIGURE safety.$1_plugin.sigterm_to_exit $s s"
}
legd_args=(--allow-root --config "$cfg" --iface-prefix vcan --development-run --lockstep 500
           --requests "$work/stand.requests" --plugin "$plugin")

# ---------------------------------------------------------------- run 1 --------------
start_sim 1
"$helper" notify "$work/notify.sock" "$work/pets" &
for _ in $(seq 50); do [ -S "$work/notify.sock" ] && break; sleep 0.1; done
lcm-logger --quiet "$work/run1.lcmlog" >/dev/null 2>&1 &
logger=$!
mkfifo "$work/stderr.fifo"
exec 3<>"$work/stderr.fifo"  # open both ends: legd writes, nobody reads (yet)
NOTIFY_SOCKET=$work/notify.sock WATCHDOG_USEC=400000 \
  "$build/daemon/app/legd" "${legd_args[@]}" >"$work/legd1.out" 2>"$work/stderr.fifo" &
legd=$!
ctl --wait-mode control --timeout 300 walk --duration 0.05 >"$work/ctl1.out" 2>&1 ||
  { cat "$work/ctl1.out" >&2; fail "never reached CONTROL"; }

# ---- 1. a stalled telemetry/log path does not stop the watchdog ----
step "stall: fill legd's stderr"
timeout 2 sh -c 'cat /dev/zero >&3' 2>/dev/null  # the pipe is full: legd's log writes block
p0=$(pets); t0=$(tick_now)
step "stall: flood LEGD_MODE"
flooded=$("$helper" flood 5)
step "stall: flood done"
p1=$(pets); t1=$(tick_now)
step "stall: measured"
echo "FIGURE safety.stall.flood_datagrams $flooded count"
echo "FIGURE safety.stall.pets_during $((p1 - p0)) count"
echo "FIGURE safety.stall.ticks_during $((t1 - t0)) ticks"
[ -n "$t0" ] && [ -n "$t1" ] || fail "no robot_state_t while stderr was blocked (telemetry stalled)"
[ "$((t1 - t0))" -gt 0 ] || fail "the loop did not tick during the stall"
[ "$((p1 - p0))" -ge 5 ] || fail "only $((p1 - p0)) WATCHDOG=1 during a 5 s stall of stderr and an LCM flood"
cat <&3 >"$work/legd1.err" &  # unblock: from now on the log is read

# ---- 2. bus-off on vcan2, through the kernel ----
step "bus-off"
cansend vcan2 20000040#0000000000000000  # CAN_ERR_FLAG | CAN_ERR_BUSOFF
wait_for "$work/legd1.err" "CAN bus-off (bus 2): CONTROL -> DAMPING" 60
[[ $(mode_now) == *DAMPING* ]] || fail "not DAMPING after bus-off: $(mode_now)"
cansend vcan2 20000100#0000000000000000  # CAN_ERR_RESTARTED
wait_for "$work/legd1.err" "CAN bus 2: the fault condition cleared" 60
ctl --wait-mode control --timeout 300 stand >"$work/ctl2.out" 2>&1 || { cat "$work/ctl2.out" >&2; fail "no CONTROL after the restart"; }

# ---- 3. ENOBUFS on vcan3 ----
step "ENOBUFS"
tc qdisc add dev vcan3 root pfifo limit 0 || fail "tc qdisc add"
wait_for "$work/legd1.err" "CAN transmit queue full (bus 3)" 60
tc qdisc del dev vcan3 root || fail "tc qdisc del"
wait_for "$work/legd1.err" "CAN bus 3: the fault condition cleared" 60
ctl --wait-mode control --timeout 300 stand >"$work/ctl3.out" 2>&1 || { cat "$work/ctl3.out" >&2; fail "no CONTROL after ENOBUFS"; }

# ---- 4. a hung plugin ----
step "hung plugin"
tune set controller/mode 3 >"$work/tune1.out" 2>&1 || { cat "$work/tune1.out" >&2; fail "mode 3 not set"; }
wait_for "$work/legd1.err" "fault: plugin overrun" 60
sleep 1  # damping commands go on
sigterm_and_wait "hung"
[ "$rc" = 1 ] || fail "exit status $rc after a hung plugin, not 1"
sleep 1
grep -aq 'did not return from a call: exiting without destroying it' "$work/legd1.err" || fail "no word of the hung plugin at exit"
# The flood's refusals, rate-limited: a few lines, then how many were left out.
grep -aq 'daemon/lcm: [0-9]* similar messages suppressed' "$work/legd1.err" || fail "the flood's refusals were not rate-limited in the log"
echo "FIGURE safety.stall.refusal_lines_logged $(grep -ac 'mode command .* refused: malformed' "$work/legd1.err") count"
kill -INT "$logger"; wait "$logger" 2>/dev/null
kill -INT "$sim"; wait "$sim"
"$build/tools/lcm/legd-plot" --no-png --output-dir "$work" "$work/run1.lcmlog" >/dev/null || fail "legd-plot"
# From the first DAMPING after the last CONTROL: every command damping (mode 2), none missing.
last_control=$(awk -F, 'NR > 1 && $4 == 3 { t = $3 } END { print t }' "$work/run1.state.csv")
bad=$(awk -F, -v t="$last_control" 'NR > 1 && $3 > t + 1 { for (j = 4; j <= 15; ++j) if ($j != 2) n++ } END { print n + 0 }' \
  "$work/run1.command.csv")
after=$(awk -F, -v t="$last_control" 'NR > 1 && $3 > t + 1 { n++ } END { print n + 0 }' "$work/run1.command.csv")
echo "FIGURE safety.hung_plugin.damping_commands_after $after count"
[ "$after" -gt 10 ] || fail "only $after commands after the plugin hung"
[ "$bad" -eq 0 ] || fail "$bad joint commands after the hang were not damping"
grep -aq LEGD_CAN_HEALTH "$work/run1.lcmlog" || fail "no LEGD_CAN_HEALTH in the log"
grep -q 'FIGURE daemon.can.can2.bus_off 1 count' "$work/legd1.out" || fail "bus-off not counted on can2"
grep -Eq 'FIGURE daemon.can.can3.tx_no_buffer [1-9]' "$work/legd1.out" || fail "ENOBUFS not counted on can3"
exec 3>&-

# ---------------------------------------------------------------- run 2 --------------
step "run 2: a segfaulting plugin"
start_sim 2
"$build/daemon/app/legd" "${legd_args[@]}" >"$work/legd2.out" 2>"$work/legd2.err" &
legd=$!
ctl --wait-mode control --timeout 300 walk --duration 0.05 >"$work/ctl4.out" 2>&1 || fail "run 2: never reached CONTROL"
# ESTOP is latched: STAND_UP refused with the reason, only CLEAR_ESTOP leaves it (to DAMPING).
ctl --wait-mode estop --timeout 60 estop >/dev/null 2>&1 || fail "no ESTOP"
ctl stand >/dev/null 2>&1
wait_for "$work/legd2.err" "request STAND_UP (id [0-9]*) refused in ESTOP: estop latched" 60
ctl --wait-mode damping --timeout 60 clear-estop >/dev/null 2>&1 || fail "CLEAR_ESTOP did not lead to DAMPING"
ctl --wait-mode control --timeout 300 stand >"$work/ctl5.out" 2>&1 || fail "run 2: no CONTROL after the estop"
tune set controller/mode 2 >"$work/tune2.out" 2>&1 || { cat "$work/tune2.out" >&2; fail "mode 2 not set"; }
wait_for "$work/legd2.err" "fault: plugin crashed (signal 11" 60
[[ $(mode_now) == *DAMPING* ]] || fail "not DAMPING after the crash: $(mode_now)"
sigterm_and_wait "crashed"
[ "$rc" = 1 ] || fail "exit status $rc after a crashed plugin, not 1"
grep -q 'the controller plugin crashed' "$work/legd2.err" || fail "no word of the crash at exit"
kill -INT "$sim"; wait "$sim"
echo "safety_test: PASS"
