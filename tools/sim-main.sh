#!/usr/bin/env bash
# The main job: the legd daemon drives the simulated robot over vcan.
#
#   tools/sim-main.sh [--distance M] [--vx M/S] BUILD_DIR      (--help: the options)
#
# Inside tools/vcan-run (natively in a private network namespace where the kernel has
# vcan, else inside user-mode Linux): legd-sim (MuJoCo, series-elastic drives, our CAN
# protocol) on vcan0-3, the legd daemon with impedance_qp and the estimator, lcm-logger,
# and legd-ctl as the operator: the robot stands up from lying, walks about a metre and
# sits down (tools/sim-mission.sh). Prints the run's FIGURE lines; leaves the LCM log,
# CSVs and a PNG in BUILD_DIR/run-<time>/ and a summary naming them. Progress lines at
# least every 5 s while it runs, out of user-mode Linux as they come (tools/vcan-run).
# Inside user-mode Linux the daemon is paced by the robot (--lockstep): a few minutes.
set -euo pipefail

usage() {
  cat <<'EOF'
Usage: tools/sim-main.sh [--distance M] [--vx M/S] BUILD_DIR
The main job: legd-sim, the legd daemon (impedance_qp, estimator), lcm-logger and
legd-ctl over vcan0-3 (natively in a private network namespace, else inside user-mode
Linux): stand up from lying, walk M metres by the daemon's estimate, sit down. Prints
progress while it runs, FIGURE lines and the paths of its outputs at the end.

Options:
  --distance M     how far to walk [m] (default 1.0, at most 20)
  --vx M/S         forward velocity command [m/s] (default 0.1, at most 0.5)
  --check          only check the arguments (legd.sh does, before it builds)
  -h, --help       print this help and exit
  --version        print the version and exit

Exit status:
  0  the mission succeeded (every step reached its mode, no fault)
  1  it failed (the step and the reason on stderr)
  2  usage error
EOF
}
usage_error() {
  printf 'sim-main.sh: error: %s\nRun with --help for more information.\n' "$*" >&2
  exit 2
}
# number NAME TEXT MAX: TEXT is a decimal number in (0, MAX]
number() {
  [[ $2 =~ ^([0-9]+(\.[0-9]*)?|\.[0-9]+)$ ]] || usage_error "$1: '$2' is not a positive decimal number"
  awk -v x="$2" -v m="$3" 'BEGIN { exit !(x > 0 && x <= m) }' || usage_error "$1: '$2' is out of range (0, $3]"
}
walk_m=1.0
vx=0.1
check=0
build_arg=""
while [ $# -gt 0 ]; do
  case $1 in
    -h|--help) usage; exit 0 ;;
    --version)
      echo "sim-main.sh (legd) $(sed -n 's/^project(legd VERSION \([0-9.]*\).*/\1/p' "$(dirname "$0")/../CMakeLists.txt")"
      exit 0 ;;
    --distance|--vx)
      [ $# -ge 2 ] || usage_error "$1 needs a value"
      if [ "$1" = --distance ]; then number "$1" "$2" 20; walk_m=$2; else number "$1" "$2" 0.5; vx=$2; fi
      shift 2 ;;
    --distance=*) number --distance "${1#*=}" 20; walk_m=${1#*=}; shift ;;
    --vx=*) number --vx "${1#*=}" 0.5; vx=${1#*=}; shift ;;
    --check) check=1; shift ;;
    -*) usage_error "unknown option '$1'" ;;
    *) [ -z "$build_arg" ] || usage_error "unexpected argument '$1'"; build_arg=$1; shift ;;
  esac
done
[ "$check" = 1 ] && exit 0
[ -n "$build_arg" ] || usage_error "no BUILD_DIR given"
[ -d "$build_arg" ] || usage_error "BUILD_DIR $build_arg is not a directory"
build_dir=$(cd "$build_arg" && pwd)
root=$(cd "$(dirname "$0")/.." && pwd)
out=$build_dir/run-$(date +%Y%m%d-%H%M%S)
echo "legd main job: daemon + simulated robot over vcan; outputs in $out"
rc=0
LEGD_MISSION_REPORT=host "$root/tools/vcan-run" -n 4 --timeout 1800 -- \
  "$root/tools/sim-mission.sh" "$build_dir" "$out" "$walk_m" "$vx" || rc=$?
# The plot and the summary on the host (gnuplot inside user-mode Linux took minutes).
[ -d "$out" ] || exit "$rc"
"$root/tools/mission-report.sh" "$build_dir" "$out" || [ "$rc" -ne 0 ] || rc=1
exit "$rc"
