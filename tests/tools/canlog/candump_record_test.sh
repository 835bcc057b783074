#!/usr/bin/env bash
# candump interop, legd-can-record -> canplayer (issue 13), inside tools/vcan-run -n 2:
#   1. cansend puts every shape a log can hold on vcan0 and vcan1 (classic, extended,
#      remote with and without a length, FD with every flags digit the kernel makes,
#      64-byte FD, error frames) while legd-can-record and `candump -L` both listen: the
#      two logs must be the same, line for line and byte for byte (timestamps included:
#      both take the kernel's receive time of the same frame).
#   2. canplayer plays legd-can-record's log back onto the interfaces while a second
#      candump -L listens: it must see the same frames in the same order.
#   candump_record_test.sh BUILD_DIR
set -uo pipefail
build=$1
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
test_name=candump_record_test
fail() { echo "$test_name: FAIL: $*" >&2; exit 1; }
record=$build/tools/canlog/legd-can-record
ifaces=(vcan0 vcan1)
all_frames=(vcan0,0:0,#FFFFFFFF vcan1,0:0,#FFFFFFFF)  # candump: every data and error frame

# Until both listeners have seen a marker frame (7FF#): process starts are slow and
# unannounced for candump. Everything up to the last marker is cut from both logs.
wait_listening() {  # FILE...
  for _ in $(seq 150); do
    cansend vcan0 7FF#00
    local all=1 f
    for f in "$@"; do grep -q ' 7FF#00' "$f" 2>/dev/null || all=0; done
    [ "$all" = 1 ] && return 0
    sleep 0.2
  done
  fail "the listeners did not start"
}
after_markers() { awk '/ 7FF#00$/ { n = NR } { line[NR] = $0 } END { for (i = n + 1; i <= NR; ++i) print line[i] }' "$1"; }
frames_of() { awk '{ $1 = ""; print substr($0, 2) }'; }  # without the timestamp

# ---- 1. legd-can-record next to candump -L ----
candump -L "${all_frames[@]}" >"$work/candump.log" 2>"$work/candump.err" &
dump=$!
"$record" -o "$work/legd.log" --iface vcan0 --iface vcan1 2>"$work/record.err" &
rec=$!
wait_listening "$work/candump.log" "$work/legd.log"
shapes=(
  vcan0 123#                        # classic, no data
  vcan0 123#1122334455667788        # classic, 8 bytes
  vcan1 1ABCDEF0#0102               # extended
  vcan0 123#R                       # remote
  vcan0 123#R5                      # remote asking for 5 bytes
  vcan1 12345678#R8                 # extended remote
  vcan0 080##0AA                    # FD: the kernel adds FDF (##4)
  vcan1 080##1AABB                  # FD BRS (##5)
  vcan0 080##2AA                    # ESI (##6)
  vcan1 080##3AA                    # BRS | ESI (##7)
  vcan0 080##1"$(printf '%02X' $(seq 0 63))"   # 64 bytes
  vcan1 0AB##1112233445566778899AABBCC          # 12 bytes
  vcan0 20000004#0004000000000000   # error frame: controller problems
  vcan1 20000040#                   # error frame: bus off, no data
)
for ((i = 0; i < ${#shapes[@]}; i += 2)); do
  cansend "${shapes[i]}" "${shapes[i + 1]}" || fail "cansend ${shapes[i]} ${shapes[i + 1]}"
done
cansend vcan1 7FE#EE  # the last one: once both have it, both have everything
for _ in $(seq 100); do
  grep -q ' 7FE#EE' "$work/candump.log" && grep -q ' 7FE#EE' "$work/legd.log" && break
  sleep 0.1
done
kill -INT "$rec"; wait "$rec" || fail "legd-can-record exited with $?: $(cat "$work/record.err")"
kill -INT "$dump"; wait "$dump" 2>/dev/null
after_markers "$work/candump.log" >"$work/candump.cut"
after_markers "$work/legd.log" >"$work/legd.cut"
n=$(wc -l <"$work/legd.cut")
echo "FIGURE candump_interop.record.frames $n count"
[ "$n" -eq $((${#shapes[@]} / 2 + 1)) ] || { cat "$work/legd.cut" >&2; fail "legd-can-record logged $n frames, want $((${#shapes[@]} / 2 + 1))"; }
# The shapes are in: remote frames, FD flags as the kernel set them, error frames.
for want in ' 123#R$' ' 123#R5$' ' 12345678#R8$' ' 080##4AA$' ' 080##5AABB$' ' 080##6AA$' ' 080##7AA$' ' 20000004#0004000000000000$' ' 20000040#$'; do
  grep -q -- "$want" "$work/legd.cut" || fail "no line matching '$want' in legd-can-record's log"
done
if ! diff "$work/candump.cut" "$work/legd.cut" >"$work/diff"; then
  cat "$work/diff" >&2
  fail "legd-can-record's log differs from candump -L's"
fi
echo "FIGURE candump_interop.record.identical_to_candump 1 bool"

# ---- 2. canplayer plays it back ----
candump -L "${all_frames[@]}" >"$work/played.log" 2>/dev/null &
dump=$!
wait_listening "$work/played.log"
canplayer -I "$work/legd.cut" || fail "canplayer refused legd-can-record's log (status $?)"
for _ in $(seq 100); do grep -q ' 7FE#EE' "$work/played.log" && break; sleep 0.1; done
kill -INT "$dump"; wait "$dump" 2>/dev/null
after_markers "$work/played.log" | frames_of >"$work/played.frames"
frames_of <"$work/legd.cut" >"$work/legd.frames"
if ! diff "$work/legd.frames" "$work/played.frames" >"$work/diff"; then
  cat "$work/diff" >&2
  fail "canplayer's playback differs from the log"
fi
echo "FIGURE candump_interop.canplayer.frames $(wc -l <"$work/played.frames") count"
echo "$test_name: PASS: $n frames of every shape logged as candump logs them, played back by canplayer frame for frame"
