#!/usr/bin/env bash
# Replay (issue 6): run the daemon with the simulated robot over vcan, recording every
# frame of the four buses; then replay the recording's replies with legd-can-replay and
# run the daemon again: it must send exactly the recorded commands, frame for frame.
# The daemon runs --lockstep (paced by the replies: deterministic given its inputs) with
# scripted requests (no LCM input). Run inside tools/vcan-run -n 4.
#   replay_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
test_name=replay_test
source "$(dirname "$0")/lib.sh"
ticks=2700
# Inside user-mode Linux the guest's rmem_max (about 200 kB) caps the recorder's receive
# buffer below what a lock-step run fills while the recorder is descheduled; raise it
# there (the guest's own kernel). Natively the sysctl is the host's: left alone.
if grep -q UML /proc/cpuinfo 2>/dev/null; then
  echo 16777216 >/proc/sys/net/core/rmem_max
fi
ifaces=(--iface can0=vcan0 --iface can1=vcan1 --iface can2=vcan2 --iface can3=vcan3)

run_daemon() {  # out-prefix
  "$build/daemon/app/legd" --allow-root --config "$src/config/legd.yaml" --iface-prefix vcan \
    --plugin "$build/controllers/impedance_qp/libimpedance_qp.so" --development-run \
    --lockstep 500 --requests "$src/tests/daemon/vcan/stand_walk_sit.requests" --ticks "$ticks" \
    >"$1.out" 2>"$1.err" || { tail -20 "$1.err" >&2; fail "legd exited with $?"; }
}
# 1. Record a run with the simulated robot.
"$build/tools/sim_can/legd-sim" --config "$src/config/legd.yaml" --iface-prefix vcan --start lying \
  >"$work/sim.out" 2>"$work/sim.err" &
sim=$!
wait_for "$work/sim.err" "legd-sim: ready"
# The recorder runs SCHED_FIFO above the daemon's priority (80): a lock-step daemon hardly
# sleeps, and a recorder it starves drops frames.
chrt -f 90 "$build/tools/canlog/legd-can-record" -o "$work/recorded.log" "${ifaces[@]}" 2>"$work/rec1.err" &
rec=$!
wait_for "$work/rec1.err" ready
run_daemon "$work/run1"
sleep 0.5
kill -INT "$rec"; wait "$rec"
kill -INT "$sim"; wait "$sim"
if grep -q 'frames lost' "$work/rec1.err"; then cat "$work/rec1.err" >&2; fail "the recorder lost frames"; fi
grep -q 'FIGURE daemon.control_ticks' "$work/run1.out" || fail "no summary from the first run"
control=$(awk '/FIGURE daemon.control_ticks/ { print $3 }' "$work/run1.out")
[ "${control:-0}" -gt 1000 ] || { cat "$work/run1.out"; fail "the first run spent only ${control:-0} ticks in CONTROL"; }

# 2. Replay the recorded replies and record the daemon again.
chrt -f 85 "$build/tools/canlog/legd-can-replay" --match tick --idle-exit 5 \
  "${ifaces[@]}" \
  "$work/recorded.log" >"$work/replay.out" 2>"$work/replay.err" &
replay=$!
sleep 1
chrt -f 90 "$build/tools/canlog/legd-can-record" -o "$work/replayed.log" "${ifaces[@]}" 2>"$work/rec2.err" &
rec=$!
wait_for "$work/rec2.err" ready
run_daemon "$work/run2"
sleep 0.5
kill -INT "$rec"; wait "$rec"
kill -INT "$replay"; wait "$replay"

same_commands "$work/recorded.log" "$work/replayed.log" replay $((ticks * 12 / 2))
n2=$(commands_of "$work/replayed.log" | wc -l)
echo "replay_test: PASS: $n2 command frames identical (daemon control ticks $control)"
