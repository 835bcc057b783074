#!/usr/bin/env bash
# The main job. Until the daemon and the simulated robot exist (issues 5 and 6) this runs
# what exists, and says so.
set -euo pipefail
build_dir=$1
echo "legd main job: the daemon and the simulated robot are not built yet (issues 5, 6)."
echo "Running what exists instead: the test suite's vcan and LCM checks."
ctest --test-dir "$build_dir" --output-on-failure -L 'vcan|lcm'
