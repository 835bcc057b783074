#!/usr/bin/env bash
# Part 5 of deb_test.sh, inside tools/vcan-run -n 4: the programs of the unpacked .deb
# only (under ROOT), each with its installed defaults: legd-sim with /etc/legd/legd.yaml,
# the daemon with the same config and the plugin it names (libimpedance_qp.so, found in
# ROOT/usr/lib/legd/controllers), lcm-logger (Debian's) and the installed legd-plot.
#   1. stand up from lying, walk 4 s at 0.1 m/s, sit down (a scripted lock-step run);
#   2. the example plugin PLUGIN (built against the installed SDK) holds the robot after
#      the stand-up.
#   deb_vcan.sh ROOT PLUGIN SOURCE_DIR WORK_DIR
set -uo pipefail
root=$1
plugin=$2
src=$3
work=$4
mkdir -p "$work"
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null' EXIT
test_name=deb_vcan
source "$src/tests/daemon/vcan/lib.sh"
unset LEGD_SOURCE_DIR LEGD_PLUGIN_PATH  # nothing from the source tree
bin=$root/usr/bin
legd_args=(--iface-prefix vcan --development-run --lockstep 2000)
# legd refuses to run as root without --allow-root (docs/cli.md); the guest runs as root.
[ "$(id -u)" -ne 0 ] || legd_args+=(--allow-root)
figure() { awk -v n="$1" '$1 == "FIGURE" && $2 == n { print $3 }' "$2"; }

start_sim() {  # NAME
  "$bin/legd-sim" --iface-prefix vcan --start lying >"$work/$1.sim.out" 2>"$work/$1.sim.err" &
  sim=$!
  wait_for "$work/$1.sim.err" "legd-sim: ready" 60
}
stop_sim() { kill -INT "$sim"; wait "$sim"; }
no_faults() {  # NAME
  grep -q 'fault:' "$work/$1.err" && { grep 'fault:' "$work/$1.err" >&2; fail "$1: the daemon faulted"; }
  [ "$(figure daemon.plugin_failures "$work/$1.out")" = 0 ] || fail "$1: plugin failures"
  [ "$(figure daemon.validation_failures "$work/$1.out")" = 0 ] || fail "$1: output validation failures"
}

# ---- 1. stand, walk, sit with the installed config and plugin ----
start_sim walk
lcm-logger --quiet "$work/walk.lcmlog" >/dev/null 2>&1 &
logger=$!
"$bin/legd" "${legd_args[@]}" --requests "$src/tests/install/stand_walk_sit.requests" --ticks 4400 \
  >"$work/walk.out" 2>"$work/walk.err" || { tail -20 "$work/walk.err" >&2; fail "the installed legd exited with $?"; }
kill -INT "$logger"; wait "$logger" 2>/dev/null
stop_sim
grep -q "controller impedance_qp .* from $root/usr/lib/legd/controllers/libimpedance_qp.so" "$work/walk.err" ||
  { grep controller "$work/walk.err" >&2; fail "the daemon did not load the installed plugin by its bare name"; }
for event in "stand-up complete: STAND_UP -> CONTROL" "request SIT_DOWN (id [0-9]*): CONTROL -> SIT_DOWN" \
             "sit-down complete: SIT_DOWN -> DAMPING"; do
  grep -q "$event" "$work/walk.err" || { tail -20 "$work/walk.err" >&2; fail "no event '$event'"; }
done
no_faults walk
control=$(figure daemon.control_ticks "$work/walk.out")
echo "FIGURE deb.installed.control_ticks $control count"
[ "${control:-0}" -ge 400 ] || fail "only ${control:-0} ticks in CONTROL"
# How far it walked, by the daemon's estimate, from the installed legd-plot's CSV.
"$bin/legd-plot" --no-png --output-dir "$work" "$work/walk.lcmlog" >"$work/plot.out" 2>&1 ||
  { cat "$work/plot.out" >&2; fail "the installed legd-plot"; }
walked=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "daemon_mode") m = i; else if ($i == "base_x") x = i; next }
                  $m == 3 { if (!seen) { x0 = $x; seen = 1 } x1 = $x } END { printf "%.3f", x1 - x0 }' "$work/walk.state.csv")
echo "FIGURE deb.installed.walked $walked m"
awk -v w="$walked" 'BEGIN { exit !(w > 0.04) }' || fail "walked only $walked m in CONTROL (4 s at 0.1 m/s asked)"

# ---- 2. the example plugin, built against the installed SDK ----
start_sim hold
"$bin/legd" "${legd_args[@]}" --plugin "$plugin" --plugin-config "$root/usr/share/doc/legd/examples/stand_hold/stand_hold.yaml" \
  --requests "$src/tests/install/stand_hold.requests" --ticks 1450 >"$work/hold.out" 2>"$work/hold.err" ||
  { tail -20 "$work/hold.err" >&2; fail "legd with the example plugin exited with $?"; }
stop_sim
grep -q "controller stand_hold 0.1.0 from $plugin" "$work/hold.err" || fail "the daemon did not load the example plugin"
grep -qF "stand-up complete: STAND_UP -> CONTROL" "$work/hold.err" || fail "never in CONTROL with the example plugin"
no_faults hold
held=$(figure daemon.control_ticks "$work/hold.out")
echo "FIGURE deb.example_plugin.control_ticks $held count"
[ "${held:-0}" -ge 150 ] || fail "only ${held:-0} ticks in CONTROL with the example plugin"
echo "$test_name: PASS: installed daemon, config and plugin: stand, walk $walked m, sit; the example plugin held $held ticks"
