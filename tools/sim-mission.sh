#!/usr/bin/env bash
# One mission of the daemon with the simulated robot: run inside tools/vcan-run (vcan0-3
# and loopback LCM exist). legd-sim answers on the buses, legd drives it, lcm-logger
# records every LCM message, legd-ctl is the operator:
#   damp -> stand (STAND_UP from lying, then CONTROL) -> walk -> stand still -> sit -> off
# While it runs, a progress line every 5 s (legd-spy --progress: robot time, the
# daemon's mode, x and distance moved since CONTROL began, ticks per second) and a line
# per step, on stderr. At the end the daemon's, the simulator's and the mission's FIGURE
# lines, then tools/mission-report.sh: legd-plot's and a summary with the paths of the
# log, the CSVs and the plot (LEGD_MISSION_REPORT=host leaves that to the caller).
#
#   tools/sim-mission.sh BUILD_DIR OUT_DIR [WALK_METRES] [VX]
#
# It walks with one continuous command until the daemon's own base estimate has moved
# WALK_METRES (default 1.0). Inside user-mode Linux (no real-time loop possible: system calls cost
# ~50 us, wake-ups are milliseconds late) the daemon runs with --lockstep: paced by the
# simulated robot's replies instead of the clock; natively it runs its real-time loop.
# Exit status 0 when every step reached its mode and the daemon never faulted.
set -uo pipefail
build=$1
out=$2
walk_m=${3:-1.0}
vx=${4:-0.1}
src=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
started=$SECONDS
log() { printf 'sim-mission: [%4d s] %s\n' "$((SECONDS - started))" "$*" >&2; }

ctl=$build/tools/lcm/legd-ctl
spy=$build/tools/lcm/legd-spy
pace=()
if grep -q 'UML' /proc/cpuinfo 2>/dev/null; then
  # A reply later than this is missing for the tick (three in a row: DAMPING, as on the
  # robot). Generous: a loaded machine running two user-mode Linux guests missed 200 ms.
  pace=(--lockstep 2000)
  log "inside user-mode Linux: the daemon is paced by the simulated robot (--lockstep)"
fi
pids=()
cleanup() { for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done; wait 2>/dev/null; }
trap cleanup EXIT

log "starting legd-sim (the simulated robot, lying) on vcan0-3"
"$build/tools/sim_can/legd-sim" --config "$src/config/legd.yaml" --iface-prefix vcan --start lying \
  >"$out/sim.out" 2>"$out/sim.err" &
sim=$!
pids+=("$sim")
for _ in $(seq 300); do grep -q 'legd-sim: ready' "$out/sim.err" && break; sleep 0.1; done
grep -q 'legd-sim: ready' "$out/sim.err" || { log "legd-sim did not start:"; cat "$out/sim.err" >&2; exit 1; }

rm -f "$out/legd.lcmlog"
lcm-logger --quiet "$out/legd.lcmlog" >"$out/logger.out" 2>&1 &
logger=$!
pids+=("$logger")

log "starting the legd daemon (impedance_qp, the estimator)"
legd_args=()
# legd refuses to run as root without --allow-root (docs/cli.md): the guest runs as root.
[ "$(id -u)" -ne 0 ] || legd_args+=(--allow-root)
"$build/daemon/app/legd" --config "$src/config/legd.yaml" --iface-prefix vcan \
  --plugin "$build/controllers/impedance_qp/libimpedance_qp.so" --development-run "${pace[@]}" "${legd_args[@]}" \
  >"$out/legd.out" 2>"$out/legd.err" &
legd=$!
pids+=("$legd")

# Progress: one long-running legd-spy (a process start costs seconds in user-mode Linux),
# a line every second into progress.last, which the walk below reads, and every 5th of
# them to stderr and progress.log.
: >"$out/progress.log"
exec 3>&2  # the reader below logs here (its own stderr is legd-spy's: /dev/null)
"$spy" --channel 'LEGD_(STATE|TIMING)' --progress 1 2>/dev/null > >(
  n=0
  while IFS= read -r line; do
    case $line in
      progress:*)
        echo "$line" >"$out/progress.last"
        if [ $((n % 5)) -eq 0 ]; then echo "$line" >>"$out/progress.log"; log "$line" 2>&3; fi
        n=$((n + 1)) ;;
    esac
  done) &
progress=$!
pids+=("$progress")

status=0
step() {  # step NAME CTL-ARGS...
  local name=$1
  shift
  log "$name: legd-ctl $*"
  if ! "$ctl" "$@" >>"$out/ctl.out" 2>&1; then
    log "$name failed"; tail -n 20 "$out/ctl.out" >&2; status=1; return 1
  fi
  log "$name: done"
}
# The walk polls the latest progress line with bash builtins only: inside user-mode Linux
# under load every process started (tail, sed, awk) costs a second or more, and a slow
# poll walks the robot far past its distance.
progress_line=""
read_progress() {  # sets progress_line (kept when the file is being rewritten)
  local line=""
  IFS= read -r line <"$out/progress.last" 2>/dev/null || true
  [ -z "$line" ] || progress_line=$line
}
base_x_mm() {  # the daemon's estimate of the base x [mm] in the latest progress line, or fails
  [[ $progress_line =~ ,\ x\ (-?)([0-9]+)\.([0-9]{3})\ m ]] || return 1
  x_mm=$((10#${BASH_REMATCH[2]} * 1000 + 10#${BASH_REMATCH[3]}))
  [ -z "${BASH_REMATCH[1]}" ] || x_mm=$((-x_mm))
}
in_control() { [[ $progress_line == *", CONTROL, "* ]]; }
mkfifo "$out/.pause" && exec 4<>"$out/.pause" && rm -f "$out/.pause"  # never has data
pause() { read -r -t "$1" -u 4 _ || true; }  # sleep(1) without starting a process
mm() { awk -v m="$1" 'BEGIN { printf "%d", m * 1000 + 0.5 }'; }
walk() {  # one continuous walk command until the estimate moved walk_m (stop-and-go
  # would ask the gait to stop mid-stride, which is not what this mission is about)
  local x0_mm goal_mm polls=0 ctl_pid x_mm
  goal_mm=$(mm "$walk_m")
  sleep 5  # a progress line from CONTROL
  read_progress
  base_x_mm || { log "no robot_state_t on LEGD_STATE (progress: $progress_line)"; return 1; }
  x0_mm=$x_mm
  log "walking at $vx m/s from x = $x0_mm mm until $goal_mm mm further"
  "$ctl" walk --duration 3600 --vx "$vx" >>"$out/ctl.out" 2>&1 &
  ctl_pid=$!
  while :; do
    pause 1
    read_progress
    in_control || { log "the daemon left CONTROL while walking:"; grep -a 'fault' "$out/legd.err" >&2; kill -INT "$ctl_pid"; wait "$ctl_pid"; return 1; }
    base_x_mm || continue
    polls=$((polls + 1))
    [ $((x_mm - x0_mm)) -lt "$goal_mm" ] || break
    [ "$polls" -lt 1800 ] || { log "did not walk $walk_m m in 1800 polls"; kill -INT "$ctl_pid"; wait "$ctl_pid"; return 1; }
  done
  kill -INT "$ctl_pid"; wait "$ctl_pid"  # legd-ctl sends zero velocity on Ctrl-C
  walked=$(awk -v d="$((x_mm - x0_mm))" 'BEGIN { printf "%.3f", d / 1000 }')
  log "walked $walked m by the daemon's estimate: stopping"
}
tune=$build/tools/lcm/legd-tune
refusals() {  # LEGD_MISSION_CHECKS=1: bad requests are refused with their reason, loop undisturbed
  [ "${LEGD_MISSION_CHECKS:-0}" = 1 ] || return 0
  local res
  res=$("$tune" --timeout 10 set controller/no_such_gain 1 2>&1); local rc=$?
  echo "$res" >>"$out/ctl.out"
  [ $rc -eq 1 ] && grep -q "unknown parameter" <<<"$res" || { log "unknown parameter not refused (exit $rc): $res"; return 1; }
  res=$("$tune" --timeout 10 set controller/torso.kp_z 1e9 2>&1); rc=$?
  [ $rc -eq 1 ] && grep -q "out of range" <<<"$res" || { log "out-of-range value not refused (exit $rc): $res"; return 1; }
  res=$("$tune" --timeout 10 set daemon/height_offset 0.005 2>&1); rc=$?
  [ $rc -eq 0 ] || { log "a valid set was refused (exit $rc): $res"; return 1; }
  step still-control --wait-mode control --timeout 10 walk --duration 0.1 --vx 0 || return 1
  log "bad parameter requests refused with their reasons; the robot stayed in CONTROL"
  echo "FIGURE mission.refusals_checked 1 bool"
}
# The first command only once legd listens (it logs "running at" after its LCM threads
# started; a mode command sent before is lost, and inside user-mode Linux legd's start
# takes seconds).
# (A line every 5 s meanwhile: the start took 11 s in a loaded guest.)
said=$SECONDS
for _ in $(seq 240); do
  grep -q 'running at' "$out/legd.err" 2>/dev/null && break
  pause 0.25
  [ $((SECONDS - said)) -lt 5 ] || { said=$SECONDS; log "waiting for legd to start (real-time set-up, plugin, LCM)"; }
done
sleep 1
walked=0
step damp --wait-mode damping --timeout 10 damp &&
  step stand --wait-mode control --timeout 60 stand &&
  refusals &&
  { sleep 2; walk; } &&
  { sleep 2; step sit --wait-mode damping --timeout 60 sit; } || status=1
sleep 1

kill -TERM "$legd"; wait "$legd"; legd_rc=$?
kill -TERM "$sim"; wait "$sim"
kill -TERM "$logger"; wait "$logger" 2>/dev/null
kill -INT "$progress"; wait "$progress" 2>/dev/null
pids=()
cat "$out/legd.out"
grep '^FIGURE' "$out/sim.out"
[ "$legd_rc" -eq 0 ] || { log "legd exited with $legd_rc:"; tail -n 30 "$out/legd.err" >&2; status=1; }
if grep -q 'fault:' "$out/ctl.out"; then log "the daemon reported a fault:"; grep 'fault:' "$out/ctl.out" >&2; status=1; fi
{
  echo "FIGURE mission.ok $((1 - status)) bool"
  echo "FIGURE mission.walk_distance_estimate ${walked} m"
  echo "FIGURE mission.wall_time $((SECONDS - started)) s"
} >"$out/mission.figures"
cat "$out/mission.figures"
# The plot and the summary: here, or on the host after the guest (LEGD_MISSION_REPORT=host,
# tools/sim-main.sh), where gnuplot takes seconds instead of minutes.
if [ "${LEGD_MISSION_REPORT:-here}" != host ]; then
  "$src/tools/mission-report.sh" "$build" "$out" || status=1
fi
exit "$status"
