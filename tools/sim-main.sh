#!/usr/bin/env bash
# The main job: the legd daemon drives the simulated robot over vcan.
#
#   tools/sim-main.sh BUILD_DIR [WALK_METRES] [VX]
#
# Inside tools/vcan-run (natively in a private network namespace where the kernel has
# vcan, else inside user-mode Linux): legd-sim (MuJoCo, series-elastic drives, our CAN
# protocol) on vcan0-3, the legd daemon with impedance_qp and the estimator, lcm-logger,
# and legd-ctl as the operator: the robot stands up from lying, walks about a metre and
# sits down (tools/sim-mission.sh). Prints the run's FIGURE lines; leaves the LCM log,
# CSVs and a PNG in BUILD_DIR/run-<time>/. Inside user-mode Linux the daemon is paced by
# the robot (--lockstep): a few minutes for the whole mission.
set -euo pipefail
build_dir=$(cd "$1" && pwd)
walk_m=${2:-1.0}
vx=${3:-0.1}
root=$(cd "$(dirname "$0")/.." && pwd)
out=$build_dir/run-$(date +%Y%m%d-%H%M%S)
echo "legd main job: daemon + simulated robot over vcan; outputs in $out"
"$root/tools/vcan-run" -n 4 --timeout 1800 -- "$root/tools/sim-mission.sh" "$build_dir" "$out" "$walk_m" "$vx"
