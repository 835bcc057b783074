#!/usr/bin/env bash
# candump interop, candump -L -> legd-can-replay (issue 13), inside tools/vcan-run -n 4:
#   1. `candump -L` (can-utils) records the daemon driving the simulated robot over
#      vcan0-3 through damping and most of a stand-up (a scripted lock-step run of 700
#      ticks: the stand-up's commands follow the measured joints), with a remote
#      frame and an error frame put on the bus in the middle;
#   2. legd-can-replay replays the devices' side of candump's log as it is (no renaming)
#      to a second run of the daemon, which must send exactly the commands of the first,
#      frame for frame, while candump records again; the replay reports clean and says
#      it skipped the remote and the error frame.
#   candump_replay_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
test_name=candump_replay_test
source "$src/tests/daemon/vcan/lib.sh"
if grep -q UML /proc/cpuinfo 2>/dev/null; then
  echo 16777216 >/proc/sys/net/core/rmem_max  # the guest's own kernel: room for candump's queue
fi
ticks=700
legd_args=(--config "$src/config/legd.yaml" --iface-prefix vcan --development-run --lockstep 2000
           --plugin "$build/controllers/impedance_qp/libimpedance_qp.so"
           --requests "$src/tests/daemon/vcan/stand_up.requests" --ticks "$ticks")
# legd refuses to run as root without --allow-root (docs/cli.md); the guest runs as root.
[ "$(id -u)" -ne 0 ] || legd_args+=(--allow-root)
all_frames=(vcan0,0:0,#FFFFFFFF vcan1,0:0,#FFFFFFFF vcan2,0:0,#FFFFFFFF vcan3,0:0,#FFFFFFFF)
start_candump() {  # FILE: candump -L on vcan0-3, waiting until it hears
  # Above the daemon's priority and with a large queue (-r): a lock-step daemon hardly
  # sleeps, and a starved candump drops frames (-d: it says so, as DROPCOUNT lines).
  chrt -f 90 candump -d -r 8000000 -L "${all_frames[@]}" >"$1" 2>/dev/null &
  dump=$!
  for _ in $(seq 150); do cansend vcan3 7FF#00; grep -q ' 7FF#00' "$1" && return 0; sleep 0.2; done
  fail "candump did not start"
}

# ---- 1. candump records a run ----
"$build/tools/sim_can/legd-sim" --config "$src/config/legd.yaml" --iface-prefix vcan --start lying \
  >"$work/sim.out" 2>"$work/sim.err" &
sim=$!
wait_for "$work/sim.err" "legd-sim: ready" 60
start_candump "$work/recorded.log"
"$build/daemon/app/legd" "${legd_args[@]}" >"$work/run1.out" 2>"$work/run1.err" &
legd=$!
# A remote and an error frame while the daemon runs (it ignores both).
wait_for "$work/recorded.log" " 000##" 60
cansend vcan1 123#R4
cansend vcan2 20000004#0004000000000000
wait "$legd" || { tail -20 "$work/run1.err" >&2; fail "legd exited with $?"; }
sleep 0.5
kill -INT "$dump"; wait "$dump" 2>/dev/null
kill -INT "$sim"; wait "$sim"
grep -q 'stand_up\|STAND_UP' "$work/run1.err" || { tail "$work/run1.err" >&2; fail "the first run never started the stand-up"; }
no_drops() { ! grep -q DROPCOUNT "$1" || { grep DROPCOUNT "$1" >&2; fail "candump dropped frames"; }; }
no_drops "$work/recorded.log"
grep -q ' 123#R4$' "$work/recorded.log" && grep -q ' 20000004#' "$work/recorded.log" ||
  fail "candump did not log the remote and the error frame"
grep -q '##5' "$work/recorded.log" || fail "no FD frame with the kernel's FDF flag (##5) in candump's log"

# ---- 2. legd-can-replay plays candump's log to a second run ----
"$build/tools/canlog/legd-can-replay" --match tick --idle-exit 5 "$work/recorded.log" \
  >"$work/replay.out" 2>"$work/replay.err" &
replay=$!
wait_for "$work/replay.err" "legd-can-replay: ready" 60
start_candump "$work/replayed.log"
"$build/daemon/app/legd" "${legd_args[@]}" >"$work/run2.out" 2>"$work/run2.err" ||
  { tail -20 "$work/run2.err" >&2; fail "legd (replayed) exited with $?"; }
sleep 0.5
kill -INT "$dump"; wait "$dump" 2>/dev/null
kill -INT "$replay"; wait "$replay"; replay_rc=$?
cat "$work/replay.out"
no_drops "$work/replayed.log"

grep -q 'FIGURE canlog.replay.remote_frames_skipped 1 count' "$work/replay.out" || fail "the remote frame was not read and skipped"
grep -q 'FIGURE canlog.replay.error_frames_skipped 1 count' "$work/replay.out" || fail "the error frame was not read and skipped"
[ "$replay_rc" -eq 0 ] || { cat "$work/replay.err" >&2; fail "legd-can-replay reported an unclean replay ($replay_rc)"; }
same_commands "$work/recorded.log" "$work/replayed.log" candump_interop.replay $((ticks * 12 / 2))
n2=$(commands_of "$work/replayed.log" | wc -l)
echo "$test_name: PASS: candump's log replayed, $n2 command frames identical"
