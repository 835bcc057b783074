#!/usr/bin/env bash
# The main job as a user runs it (issue 13): tools/sim-main.sh (what `./legd.sh sim` runs
# after its build) with a short walk. It makes its own vcan interfaces (tools/vcan-run,
# user-mode Linux where the kernel has no CAN), so this test is not wrapped in vcan-run.
# Every line it prints is stamped here, on the host, as it arrives:
#   - no gap of more than 10 s between two lines from the first to the last (the
#     progress streams out of user-mode Linux while the mission runs);
#   - progress lines (robot time, mode, x, moved, ticks/s) and a line per step;
#   - the mission succeeded, and the summary names a log, CSVs and a plot that exist;
#   - legd-plot's figures say the log spans robot time (not wall-clock time).
# LEGD_MISSION_CHECKS=1: the mission also checks that bad parameter requests are refused.
#   main_job_test.sh BUILD_DIR SOURCE_DIR [DISTANCE]
set -uo pipefail
build=$1
src=$2
distance=${3:-0.2}
test_name=main_job_test
fail() { echo "$test_name: FAIL: $*" >&2; exit 1; }
work=$(mktemp -d)
trap '[ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT

start=$EPOCHREALTIME
LEGD_MISSION_CHECKS=1 "$src/tools/sim-main.sh" --distance "$distance" "$build" 2>&1 |
  while IFS= read -r line; do
    printf '%s %s\n' "$EPOCHREALTIME" "$line" >>"$work/stamped"
    printf '%s\n' "$line"
  done
rc=${PIPESTATUS[0]}
[ -s "$work/stamped" ] || fail "the main job printed nothing"
awk -v t0="$start" '{ gap = $1 - (NR == 1 ? t0 : prev); if (gap > max) { max = gap; at = NR } prev = $1 }
     END { printf "%.1f %d %.1f\n", max, at, prev - t0 }' "$work/stamped" >"$work/gaps"
read -r max_gap at total <"$work/gaps"
echo "FIGURE main_job.max_silence $max_gap s"
echo "FIGURE main_job.wall_time $total s"
echo "FIGURE main_job.progress_lines $(grep -c ' progress: robot ' "$work/stamped") count"
[ "$rc" -eq 0 ] || fail "tools/sim-main.sh exited $rc"
awk -v g="$max_gap" 'BEGIN { exit !(g <= 10) }' ||
  fail "silent for $max_gap s before line $at: $(sed -n "${at}p" "$work/stamped")"
grep -q ' progress: robot [0-9.]* s, CONTROL, x [-0-9.]* m, moved [0-9.]* m, [0-9]* ticks/s' "$work/stamped" ||
  fail "no progress line in CONTROL"
for step in "damp: done" "stand: done" "walking at" "sit: done"; do
  grep -q "sim-mission: \[ *[0-9]* s\] .*$step" "$work/stamped" || fail "no line for the step '$step'"
done
grep -q 'Summary: mission ok, walked' "$work/stamped" || fail "no summary saying the mission is ok"
for what in "LCM log" "plot"; do
  path=$(sed -n "s/^[0-9.]*   $what: *\([^ ]*\).*/\1/p" "$work/stamped")
  [ -s "$path" ] || fail "the summary's $what '$path' does not exist"
done
csvs=$(sed -n 's/^[0-9.]*   CSV: *//p' "$work/stamped")
[ -n "$csvs" ] || fail "the summary names no CSV"
for csv in $csvs; do [ -s "$csv" ] || fail "the summary's CSV $csv does not exist"; done
robot_time=$(sed -n 's/^[0-9.]* FIGURE log.robot_time \([0-9.]*\) s$/\1/p' "$work/stamped")
[ -n "$robot_time" ] || fail "no FIGURE log.robot_time from legd-plot"
# The daemon's ticks at 400 Hz are the plot's time: legd-plot's robot time and the
# daemon's tick count agree (the wall clock inside user-mode Linux runs several times longer).
ticks=$(sed -n 's/^[0-9.]* FIGURE daemon.ticks \([0-9]*\) count$/\1/p' "$work/stamped")
[ -n "$ticks" ] || fail "no FIGURE daemon.ticks"
awk -v r="$robot_time" -v n="$ticks" 'BEGIN { d = r - n / 400; exit !(d < 2 && d > -2) }' ||
  fail "legd-plot's robot time $robot_time s is not the daemon's $ticks ticks at 400 Hz"
echo "$test_name: PASS: the main job's longest silence $max_gap s of $total s; summary and outputs in place"
