#!/usr/bin/env bash
# fig4.sh BUILD_DIR [OUT_DIR]: the paper's Fig. 4 for both controllers on one plot. Runs
# legd-scenario on fig4_push.yaml (impedance_qp, Table 2 gains) and fig4_hqp_push.yaml (the
# HQP baseline, Table 2 gains): 30 N down on the standing torso for 4 s. Writes both CSVs,
# OUT_DIR/fig4.png (push force and both estimates K_d,z e_z; both torso height errors) and
# prints the scenarios' FIGURE lines. Exit status: 0 both passed, 1 a scenario failed or
# gnuplot is missing, 2 usage.
set -euo pipefail
if [ $# -lt 1 ] || [ $# -gt 2 ] || [ "${1:-}" = "--help" ]; then
  sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
  [ "${1:-}" = "--help" ] && exit 0
  exit 2
fi
build=$(cd "$1" && pwd)
out=${2:-$build/fig4}
src=$(cd "$(dirname "$0")/../.." && pwd)
mkdir -p "$out"
out=$(cd "$out" && pwd)
scenario="$build/tools/scenario/legd-scenario"
status=0
"$scenario" "$src/tools/scenario/scenarios/fig4_push.yaml" --output-dir "$out" \
  --plugin "$build/controllers/impedance_qp/libimpedance_qp.so" | grep -E '^(FIGURE|PASS|FAIL)' || status=1
"$scenario" "$src/tools/scenario/scenarios/fig4_hqp_push.yaml" --output-dir "$out" \
  --plugin "$build/controllers/hqp/libhqp.so" | grep -E '^(FIGURE|PASS|FAIL)' || status=1
if ! command -v gnuplot >/dev/null; then
  echo "fig4.sh: gnuplot is not installed (tools/install-deps.sh installs it): no PNG" >&2
  exit 1
fi
for csv in "$out/fig4_push.csv" "$out/fig4_hqp_push.csv"; do
  for column in t e_z push_fz; do  # gnuplot only warns about a missing column
    if ! head -n 1 "$csv" | tr ',' '\n' | grep -qx "$column"; then
      echo "fig4.sh: $csv: no column '$column' (docs/scenarios.md, CSV columns)" >&2
      exit 1
    fi
  done
done
# CSV columns by name (docs/scenarios.md): t, e_z [m], push_fz [N]; K_d,z e_z from e_z
# and each controller's K_d,z (Table 2: 500 N/m proposed, 40 1/s^2 HQP).
gnuplot <<GP
set terminal pngcairo size 1000,800 font ",10"
set output "$out/fig4.png"
set datafile separator ","
set key autotitle columnhead
set grid
set multiplot layout 2,1 title "Fig. 4 (Xin et al. 2020): 30 N down on the standing torso, Table 2 gains"
set ylabel "push, estimate -K_{d,z} e_z"
set xlabel "t [s]"
plot "$out/fig4_push.csv" u "t":(-column("push_fz")) w l lw 2 t "push (down) [N]", \
     "" u "t":(-500*column("e_z")) w l t "proposed: -K_{d,z} e_z [N] (K_{d,z} = 500 N/m)", \
     "$out/fig4_hqp_push.csv" u "t":(-40*column("e_z")) w l t "HQP: -K_{d,z} e_z (K_{d,z} = 40 1/s^2)"
set ylabel "torso height error e_z [mm]"
plot "$out/fig4_push.csv" u "t":(1000*column("e_z")) w l t "proposed", \
     "$out/fig4_hqp_push.csv" u "t":(1000*column("e_z")) w l t "HQP"
unset multiplot
GP
echo "plot: $out/fig4.png"
exit $status
