#!/usr/bin/env bash
# The main job: the daemon drives the simulated robot over vcan.
#
# The daemon itself (issue 6) is not built yet. Until it is, this runs what exists, and
# says so: the MuJoCo robot standing under a joint-impedance hold (legd-sim-demo), then
# the simulated robot on four vcan buses served by a host client, recorded and replayed
# (test_sim_can_vcan, inside user-mode Linux where the kernel has no CAN).
set -euo pipefail
build_dir=$1
shift || true

echo "legd main job: the legd daemon is not built yet (issue 6)."
echo "Running what exists instead:"
echo
echo "== 1/2 the simulated robot standing for 10 s (MuJoCo, series-elastic drives) =="
"$build_dir/tools/sim/legd-sim-demo" --seconds 10
echo
echo "== 2/2 the simulated robot on vcan0-3, synced by a host client; record and replay =="
ctest --test-dir "$build_dir" --output-on-failure -R '^test_sim_can_vcan$'
