#!/usr/bin/env bash
# The end of a mission (tools/sim-mission.sh): legd-plot on its LCM log, legd-plot's
# FIGURE lines, and a summary with the paths of the log, the CSVs and the plot. The main
# job (tools/sim-main.sh) runs it on the host after the guest has ended: gnuplot took
# minutes inside user-mode Linux and seconds outside.
#   tools/mission-report.sh BUILD_DIR OUT_DIR
# OUT_DIR/mission.figures holds the mission's own FIGURE lines (mission.ok, ...).
set -uo pipefail
build=$1
out=$2
started=$SECONDS
log() { printf 'mission-report: [%4d s] %s\n' "$((SECONDS - started))" "$*" >&2; }
plot=$build/tools/lcm/legd-plot
if [ -x "$plot" ] && [ -s "$out/legd.lcmlog" ]; then
  log "legd-plot $out/legd.lcmlog"
  "$plot" --output-dir "$out" "$out/legd.lcmlog" >"$out/plot.out" 2>&1 &
  plotting=$!
  while kill -0 "$plotting" 2>/dev/null; do  # a line at least every 5 s while it works
    for _ in 1 2 3 4 5 6 7 8 9 10; do kill -0 "$plotting" 2>/dev/null && sleep 0.5; done
    kill -0 "$plotting" 2>/dev/null && log "legd-plot still working"
  done
  wait "$plotting" || log "legd-plot failed (see $out/plot.out): $(tail -n 1 "$out/plot.out")"
  grep '^FIGURE' "$out/plot.out"
fi
figure() { awk -v n="$1" '$1 == "FIGURE" && $2 == n { print $3; exit }' "$out/mission.figures" "$out/plot.out" 2>/dev/null; }
ok=$(figure mission.ok)
{
  echo
  echo "Summary: $([ "$ok" = 1 ] && echo "mission ok" || echo "mission FAILED"), walked" \
       "$(figure mission.walk_distance_estimate) m (the daemon's estimate) in $(figure log.mode.CONTROL) s" \
       "of CONTROL, $(figure log.robot_time) s of robot time, $(figure mission.wall_time) s of wall clock"
  echo "  LCM log: $out/legd.lcmlog"
  echo "  CSV:     $(cd "$out" && ls legd.*.csv 2>/dev/null | sed "s|^|$out/|" | tr '\n' ' ')"
  echo "  plot:    $out/legd.png$([ -s "$out/legd.png" ] || echo ' (none: see plot.out)')"
  echo "  logs:    $out/legd.err, sim.err, ctl.out, progress.log, plot.out"
} >&2
[ "$ok" = 1 ]
