#!/usr/bin/env bash
# Faults over vcan (issue 6), with the real binaries; run inside tools/vcan-run -n 4.
#   1. A drive goes silent in CONTROL (legd-sim --silent 5@2000): DAMPING within 10 ms
#      (4 ticks at 400 Hz), every joint damped, the fault named in LEGD_EVENT.
#   2. The plugin's output turns NaN (test plugin hold_fault, parameter fault = 1 set with
#      legd-tune): nothing of it reaches the bus, DAMPING, the fault named.
# The daemon runs --lockstep (paced by the simulated robot) with scripted requests.
#   faults_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
test_name=faults_test
source "$(dirname "$0")/lib.sh"
legd_args=(--allow-root --config "$src/config/legd.yaml" --iface-prefix vcan --development-run --lockstep 500
           --requests "$src/tests/daemon/vcan/stand_up.requests")

# ---- 1. silent drive ----
silent_sync=2000  # legd-sim counts SYNC ticks; the daemon's loop tick is one less
"$build/tools/sim_can/legd-sim" --config "$src/config/legd.yaml" --iface-prefix vcan --start lying \
  --silent "5@$silent_sync" >"$work/sim1.out" 2>"$work/sim1.err" &
sim=$!
wait_for "$work/sim1.err" "legd-sim: ready"
lcm-logger --quiet "$work/silent.lcmlog" >/dev/null 2>&1 &
logger=$!
sleep 0.5
"$build/daemon/app/legd" "${legd_args[@]}" --plugin "$build/controllers/impedance_qp/libimpedance_qp.so" \
  --ticks 2100 >"$work/legd1.out" 2>"$work/legd1.err" || { tail "$work/legd1.err" >&2; fail "legd exited with $?"; }
sleep 0.5
kill -INT "$logger"; wait "$logger" 2>/dev/null
kill -INT "$sim"; wait "$sim"
"$build/tools/lcm/legd-plot" --no-png --output-dir "$work" "$work/silent.lcmlog" >/dev/null || fail "legd-plot"
# First DAMPING tick after CONTROL, from robot_state_t (column 4 daemon_mode, 3 tick).
damp_tick=$(awk -F, 'NR > 1 { if ($4 == 3) c = 1; else if (c && $4 == 1) { print $3; exit } }' "$work/silent.state.csv")
[ -n "$damp_tick" ] || fail "never went from CONTROL to DAMPING"
last_reply=$((silent_sync - 2))  # loop tick of the last answered SYNC
ticks=$((damp_tick - last_reply))
echo "FIGURE faults.silent_drive.ticks_to_damping $ticks ticks"
echo "FIGURE faults.silent_drive.ms_to_damping $(awk -v t="$ticks" 'BEGIN { printf "%.1f", t * 2.5 }') ms"
[ "$ticks" -le 4 ] || fail "DAMPING $ticks ticks after the drive's last reply (limit 4 = 10 ms)"
# The event in the daemon's log (every event_t is logged too; LCM itself is best effort).
grep -q 'fault: drive stale (joint 5' "$work/legd1.err" || { cat "$work/legd1.err" >&2; fail "no 'drive stale (joint 5' event"; }
# Every command from that tick on is damping (mode 2) for every joint.
bad=$(awk -F, -v t="$damp_tick" 'NR > 1 && $3 >= t { for (j = 4; j <= 15; ++j) if ($j != 2) n++ } END { print n + 0 }' \
  "$work/silent.command.csv")
[ "$bad" -eq 0 ] || fail "$bad joint commands after the fault were not damping"

# ---- 2. NaN from the plugin ----
"$build/tools/sim_can/legd-sim" --config "$src/config/legd.yaml" --iface-prefix vcan --start lying \
  >"$work/sim2.out" 2>"$work/sim2.err" &
sim=$!
wait_for "$work/sim2.err" "legd-sim: ready"
lcm-logger --quiet "$work/nan.lcmlog" >/dev/null 2>&1 &
logger=$!
sleep 0.5
"$build/daemon/app/legd" "${legd_args[@]}" --plugin "$build/tests/daemon/app/libtest_plugin_hold_fault.so" \
  >"$work/legd2.out" 2>"$work/legd2.err" &
legd=$!
"$build/tools/lcm/legd-ctl" --wait-mode control --timeout 120 walk --duration 0.05 --vx 0 >"$work/ctl.out" 2>&1 ||
  { cat "$work/ctl.out" >&2; fail "never reached CONTROL with hold_fault"; }
"$build/tools/lcm/legd-tune" --timeout 20 set controller/fault 1 >"$work/tune.out" 2>&1 ||
  { cat "$work/tune.out" >&2; fail "legd-tune set controller/fault 1 was not accepted"; }
sleep 2
kill -TERM "$legd"; wait "$legd"
sleep 0.5
kill -INT "$logger"; wait "$logger" 2>/dev/null
kill -INT "$sim"; wait "$sim"
"$build/tools/lcm/legd-plot" --no-png --output-dir "$work" "$work/nan.lcmlog" >/dev/null || fail "legd-plot"
grep -q 'output validation failed (joint 4, detail 772)' "$work/legd2.err" ||
  fail "no 'output validation failed (joint 4, detail 772)' event (not finite, joint 4)"
! grep -qi 'nan' "$work/nan.command.csv" || fail "a NaN reached the commands"
final=$(awk -F, 'NR > 1 { m = $4 } END { print m }' "$work/nan.state.csv")
[ "$final" = 1 ] || fail "ended in mode $final, not DAMPING (1)"
grep -q 'FIGURE daemon.validation_failures 1 count' "$work/legd2.out" || { grep validation "$work/legd2.out" >&2; fail "validation failures not 1"; }
echo "FIGURE faults.nan_output.validation_failures 1 count"
echo "faults_test: PASS"
