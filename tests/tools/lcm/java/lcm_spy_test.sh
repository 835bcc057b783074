#!/usr/bin/env bash
# lcm-spy's view of legd's types, headless (issue 13), inside tools/netns-run:
# publish_samples sends one sample of every legd_msgs type, Debian's lcm-logger logs them,
# and DecodeLog decodes every logged message through legd-msgs.jar the way lcm-spy does
# (its LCMTypeDatabase, by fingerprint), encoding each again to the same bytes. DecodeLog
# runs through legd-lcm-spy itself (LEGD_LCM_SPY_CLASS): the JVM, options and class path
# lcm-spy gets (Java 17 would refuse to start with Debian's -Xincgc). Then lcm-spy itself
# through the wrapper, without a display: it must start and find the types.
#   lcm_spy_test.sh PUBLISH_SAMPLES LEGD_LCM_SPY TEST_CLASSES_DIR
set -uo pipefail
publish=$1
spy=$2
classes=$3
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
fail() { echo "lcm_spy_test: FAIL: $*" >&2; exit 1; }
lcm-logger --quiet "$work/samples.lcm" >"$work/logger.out" 2>&1 &
logger=$!
sleep 1  # lcm-logger has subscribed (no ready message of its own)
"$publish" || fail "publish_samples failed"
sleep 0.5
kill -INT "$logger"; wait "$logger" 2>/dev/null
[ -s "$work/samples.lcm" ] || fail "lcm-logger logged nothing"
LEGD_LCM_SPY_CLASS=DecodeLog CLASSPATH=$classes "$spy" -- "$work/samples.lcm" >"$work/decoded" 2>&1
rc=$?
cat "$work/decoded"
[ "$rc" -eq 0 ] || fail "DecodeLog through legd-lcm-spy exited $rc"
types=$(awk '$3 == "ok" { print $2 }' "$work/decoded" | sort -u)
n=$(echo "$types" | grep -c .)
echo "FIGURE lcm_spy.types_decoded $n count"
for type in robot_state_t robot_info_t joint_command_t controller_status_t loop_timing_t event_t \
            param_desc_t param_list_t param_get_t param_set_t param_ack_t mode_command_t can_health_t; do
  grep -qx "legd_msgs.$type" <<<"$types" || fail "no logged $type decoded"
done
grep -q '^LEGD_STATE legd_msgs.robot_state_t ok .*num_joints=12' "$work/decoded" || fail "robot_state_t's fields did not come through"
# lcm-spy itself through the wrapper: it starts (no -Xincgc refusal), finds all thirteen
# types on its class path, and stops only where it opens its window (no display here).
spy_out=$(env -u DISPLAY timeout 60 "$spy" 2>&1); spy_rc=$?
grep -q 'Found 13 LCM types' <<<"$spy_out" || { echo "$spy_out" >&2; fail "lcm-spy did not find the 13 legd types"; }
grep -q 'HeadlessException' <<<"$spy_out" || { echo "$spy_out" >&2; fail "lcm-spy did not get as far as its window"; }
[ "$spy_rc" -eq 1 ] || fail "legd-lcm-spy without a display exited $spy_rc (want 1)"
echo "lcm_spy_test: PASS: $n types logged and decoded through legd-msgs.jar as lcm-spy finds them; lcm-spy starts with them"
