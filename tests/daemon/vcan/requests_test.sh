#!/usr/bin/env bash
# Bad requests and controller reloads against the running daemon over vcan (issue 6),
# with the real binaries; run inside tools/vcan-run -n 4. The robot stands in CONTROL
# (scripted stand-up, impedance_qp from a copy of its plugin file and YAML) while:
#   1. legd-test-bad-requests sends stale, future, unknown, out-of-range, NaN and
#      wrong-type LCM requests: each refused with its reason, the loop undisturbed;
#   2. SIGHUP after the YAML changed (torso z stiffness 1000 -> 1400): the new instance
#      switched in at a tick boundary, legd-tune reads 1400, still CONTROL;
#   3. SIGHUP with a broken YAML: refused with the file, line and key; 1400 stays;
#   4. SIGHUP after the plugin file was replaced (a new build): refused, told to restart.
# Ends with the daemon's figures: one switch, no plugin or validation failure.
#   requests_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
test_name=requests_test
source "$(dirname "$0")/lib.sh"
tune() { "$build/tools/lcm/legd-tune" --timeout 20 "$@"; }

cp "$build/controllers/impedance_qp/libimpedance_qp.so" "$work/libimpedance_qp.so"
cp "$src/controllers/impedance_qp/impedance_qp.yaml" "$work/impedance_qp.yaml"

"$build/tools/sim_can/legd-sim" --config "$src/config/legd.yaml" --iface-prefix vcan --start lying \
  >"$work/sim.out" 2>"$work/sim.err" &
wait_for "$work/sim.err" "legd-sim: ready"
"$build/daemon/app/legd" --allow-root --config "$src/config/legd.yaml" --iface-prefix vcan --development-run \
  --lockstep 500 --requests "$src/tests/daemon/vcan/stand_up.requests" \
  --plugin "$work/libimpedance_qp.so" --plugin-config "$work/impedance_qp.yaml" \
  >"$work/legd.out" 2>"$work/legd.err" &
legd=$!
wait_for "$work/legd.err" "stand-up complete" 600

# ---- 1. bad requests ----
"$build/tests/daemon/vcan/legd-test-bad-requests" --timeout 60 || { tail -n 20 "$work/legd.err" >&2; fail "bad requests"; }

# ---- 2. a reload with new gains ----
tune get controller/torso.kp_z | grep -q '= 1000' || fail "kp_z is not 1000 before the reload"
sed -i 's/stiffness: \[1000, 800, 1000, 200, 200, 200\]/stiffness: [1000, 800, 1400, 200, 200, 200]/' "$work/impedance_qp.yaml"
grep -q '1400' "$work/impedance_qp.yaml" || fail "the YAML edit did not take"
kill -HUP "$legd"
wait_for "$work/legd.err" "controller switched (switch 1) in CONTROL" 120
wait_for "$work/legd.err" "controller impedance_qp switched in" 30
tune get controller/torso.kp_z >"$work/get2.out" 2>&1
grep -q '= 1400' "$work/get2.out" || { cat "$work/get2.out" >&2; fail "kp_z after the reload is not 1400"; }
echo "FIGURE requests.reload.kp_z $(awk '{ print $3 }' "$work/get2.out") N/m"

# ---- 3. a broken YAML ----
cp "$work/impedance_qp.yaml" "$work/good.yaml"
printf 'torso:\n  stifness: [1, 2, 3, 4, 5, 6]\n' >"$work/impedance_qp.yaml"
kill -HUP "$legd"
wait_for "$work/legd.err" "refused, the running controller stays" 60
grep 'refused, the running controller stays' "$work/legd.err" | head -n 1 | grep -q 'impedance_qp.yaml:2' ||
  { grep refused "$work/legd.err" >&2; fail "the refusal does not name the file and line"; }
grep 'refused, the running controller stays' "$work/legd.err" | head -n 1 | grep -q 'stifness' ||
  fail "the refusal does not name the key"
tune get controller/torso.kp_z | grep -q '= 1400' || fail "kp_z changed by a refused reload"

# ---- 4. the plugin file replaced by a new build ----
cp "$work/good.yaml" "$work/impedance_qp.yaml"
cp "$work/libimpedance_qp.so" "$work/new.so" && mv "$work/new.so" "$work/libimpedance_qp.so"
kill -HUP "$legd"
wait_for "$work/legd.err" "changed on disk since legd loaded it" 60

# Still standing in CONTROL, ticking.
tune get daemon/height_offset >/dev/null || fail "the daemon stopped answering"
kill -TERM "$legd"
wait "$legd" || fail "legd exited with $?"
grep -q 'FIGURE daemon.controller_switches 1 count' "$work/legd.out" || fail "not exactly one switch"
grep -q 'FIGURE daemon.plugin_failures 0 count' "$work/legd.out" || fail "plugin failures"
grep -q 'FIGURE daemon.validation_failures 0 count' "$work/legd.out" || fail "validation failures"
! grep -q 'fault:' "$work/legd.err" || { grep 'fault:' "$work/legd.err" >&2; fail "a fault during the test"; }
grep -q 'stopped in DAMPING' "$work/legd.err" || { tail -n 5 "$work/legd.err" >&2; fail "did not stop from CONTROL"; }
grep 'FIGURE daemon.\(controller_switches\|control_ticks\|requests_refused\)' "$work/legd.out"
echo "requests_test: PASS"
