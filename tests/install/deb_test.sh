#!/usr/bin/env bash
# The .deb from end to end (issue 13):
#   1. cpack builds it; its control data (Depends from dpkg-shlibdeps, conffiles,
#      maintainer scripts) and its file list are what they should be;
#   2. it is unpacked into a scratch root; systemd-sysusers creates the user legd there
#      from the package's sysusers.d entry, and the package's unit passes
#      `systemd-analyze verify` (its binary and man page those of the root);
#   3. the installed programs find their installed config, data and plugin by themselves
#      (legd-bus-budget loads /etc/legd/legd.yaml with its URDF; legd-scenario runs an
#      installed scenario);
#   4. examples/stand_hold, as installed, builds out of tree against the installed SDK
#      (find_package(legd)), exports only the entry point, and legd-scenario hosts it;
#   5. inside tools/vcan-run (user-mode Linux where the kernel has no CAN): the installed
#      daemon, with the installed config and plugin, drives the installed legd-sim over
#      vcan0-3 through stand-up, a walk and a sit-down; then it runs the example plugin.
#   deb_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap '[ -n "${LEGD_TEST_KEEP:-}" ] && echo "kept $work" || rm -rf "$work"' EXIT
test_name=deb_test
fail() { echo "$test_name: FAIL: $*" >&2; exit 1; }
root=$work/root
mkdir -p "$root"

# ---- 1. the package ----
start=$SECONDS
cpack --config "$build/CPackConfig.cmake" -B "$work/pkg" >"$work/cpack.log" 2>&1 ||
  { tail -30 "$work/cpack.log" >&2; fail "cpack failed"; }
echo "FIGURE deb.cpack_seconds $((SECONDS - start)) s"
deb=$(ls "$work"/pkg/legd_*.deb 2>/dev/null | head -n 1)
[ -f "$deb" ] || fail "no legd_*.deb in $work/pkg"
echo "FIGURE deb.size $(( $(stat -c %s "$deb") / 1024 )) KiB"
dpkg-deb --info "$deb" >"$work/info" || fail "dpkg-deb --info"
depends=$(sed -n 's/^ Depends: //p' "$work/info")
echo "deb_test: Depends: $depends"
for lib in libc6 libstdc++6 liblcm1 libspdlog libfmt libyaml-cpp libsystemd0 libmujoco systemd; do
  [[ $depends == *"$lib"* ]] || fail "Depends lacks $lib: $depends"
done
grep -q '^ Recommends: .*liblcm-bin' "$work/info" || fail "Recommends lacks liblcm-bin"
dpkg-deb --ctrl-tarfile "$deb" | tar -t >"$work/control.list"
for f in conffiles postinst prerm postrm; do grep -q "^./$f$" "$work/control.list" || fail "no $f in the control archive"; done
dpkg-deb --contents "$deb" | awk '{ print $6 }' >"$work/contents"
arch_cmake=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$build/CMakeCache.txt")/cmake/legd
for f in ./usr/bin/legd ./usr/bin/legd-sim ./usr/bin/legd-scenario ./usr/bin/legd-can-record \
         ./usr/bin/legd-can-replay ./usr/bin/legd-spy ./usr/bin/legd-tune ./usr/bin/legd-ctl \
         ./usr/bin/legd-plot ./usr/bin/legd-bus-budget ./usr/lib/legd/controllers/libimpedance_qp.so \
         ./etc/legd/legd.yaml ./etc/legd/impedance_qp.yaml ./usr/lib/systemd/system/legd.service \
         ./usr/lib/sysusers.d/legd.conf ./usr/share/legd/config/legd.yaml \
         ./usr/share/legd/config/robot/anymal_b.urdf ./usr/share/legd/scenarios/stand.yaml \
         ./usr/include/legd/controller/plugin_api.h ./usr/include/legd/controller/plugin.hpp ./usr/include/legd/controller/envelope.hpp \
         "./usr/$arch_cmake/legdConfig.cmake" "./usr/$arch_cmake/LegdPluginHelpers.cmake" \
         "./usr/$arch_cmake/plugin.map" ./usr/share/doc/legd/examples/stand_hold/stand_hold.cpp \
         ./usr/share/doc/legd/examples/systemd-networkd/80-legd-can0.network \
         ./usr/bin/legd-lcm-spy ./usr/share/java/legd-msgs.jar; do
  grep -qxF "$f" "$work/contents" || fail "the package lacks $f"
done
for man in "$build"/man/*.1; do
  [ -e "$man" ] || continue
  grep -qxF "./usr/share/man/man1/$(basename "$man").gz" "$work/contents" || fail "the package lacks the man page $(basename "$man")"
done
if grep -E '/test_|/bench_|libtest_plugin' "$work/contents"; then fail "tests or benchmarks in the package"; fi
echo "FIGURE deb.files $(grep -cv '/$' "$work/contents") count"

# ---- 2. a scratch root: the user, the unit ----
dpkg-deb -x "$deb" "$root" || fail "dpkg-deb -x"
systemd-sysusers --root="$root" >"$work/sysusers.log" 2>&1 || { cat "$work/sysusers.log" >&2; fail "systemd-sysusers"; }
grep -q '^legd:' "$root/etc/passwd" && grep -q '^legd:' "$root/etc/group" || fail "no user or group legd after systemd-sysusers"
# systemd-analyze verify of the packaged unit. The root holds the package only, not the
# system it will run on (no systemd units, no /bin/kill), so the unit is verified with its
# paths into /usr mapped into the root and man reading the package's pages.
unit=$root/usr/lib/systemd/system/legd.service
sed "s|^ExecStart=/usr/bin/legd |ExecStart=$root/usr/bin/legd |" "$unit" >"$work/legd.service"
grep -q "^ExecStart=$root/usr/bin/legd --config /etc/legd/legd.yaml " "$work/legd.service" ||
  fail "the unit's ExecStart is not /usr/bin/legd --config /etc/legd/legd.yaml"
[ -f "$root/etc/legd/legd.yaml" ] || fail "no /etc/legd/legd.yaml for the unit's --config"
grep -q '^User=legd$' "$unit" || fail "the unit does not run as legd"
verify=$(MANPATH="$root/usr/share/man" systemd-analyze verify "$work/legd.service" 2>&1); rc=$?
echo "$verify" | sed 's/^/systemd-analyze: /'
[ "$rc" -eq 0 ] || fail "systemd-analyze verify exited $rc"
if echo "$verify" | grep -v 'Failed to resolve user' | grep -qi -e error -e unknown -e invalid -e failed; then
  fail "systemd-analyze verify has something to say about legd.service"
fi
echo "FIGURE deb.unit_verified 1 bool"

# ---- 3. the installed programs find their files ----
unset LEGD_SOURCE_DIR LEGD_PLUGIN_PATH  # nothing from the source tree
bin=$root/usr/bin
for p in "$bin"/legd*; do "$p" --version >/dev/null || fail "$p --version"; done
# legd-lcm-spy takes the jar beside it (share/java), and lcm-spy finds the 13 types in it.
spy_out=$(env -u DISPLAY timeout 60 "$bin/legd-lcm-spy" 2>&1)
grep -q 'Found 13 LCM types' <<<"$spy_out" || { echo "$spy_out" >&2; fail "the installed legd-lcm-spy"; }
"$bin/legd-bus-budget" >"$work/budget.out" 2>&1 || { cat "$work/budget.out" >&2; fail "legd-bus-budget with the installed config"; }
grep -q 'FIGURE can.bus_load.can0' "$work/budget.out" || fail "legd-bus-budget printed no load"

# The CAN-at-boot example: one systemd-networkd file per bus of the installed legd.yaml,
# with that bus's bit rates and FD mode (a copy that disagreed would bring a bus up at
# the wrong rate).
networkd=$root/usr/share/doc/legd/examples/systemd-networkd
awk '/^can:/ { c = 1; next } c && /^  buses:/ { b = 1; next } c && b && /^    [a-z0-9_]+:/ { bus = $1; sub(":", "", bus) }
     c && b && /^      (fd|nominal_bitrate|data_bitrate):/ { k = $1; sub(":", "", k); print bus, k, $2 }
     c && /^  [a-z]/ && !/^  buses:/ { b = 0 } /^[a-z]/ && !/^can:/ { c = 0 }' "$root/etc/legd/legd.yaml" >"$work/buses"
[ "$(awk '{ print $1 }' "$work/buses" | sort -u | wc -l)" -ge 1 ] || fail "no can.buses read from the installed legd.yaml"
rate() { awk -v r="$1" 'BEGIN { n = r + 0; if (r ~ /M$/) n *= 1000000; else if (r ~ /K$/) n *= 1000; printf "%d", n }'; }
buses=0
for bus in $(awk '{ print $1 }' "$work/buses" | sort -u); do
  file=$(grep -lx "Name=$bus" "$networkd"/*.network 2>/dev/null | head -n 1)
  [ -n "$file" ] || fail "no systemd-networkd example for the bus $bus"
  want_fd=$(awk -v b="$bus" '$1 == b && $2 == "fd" { print $3 }' "$work/buses")
  want_nominal=$(awk -v b="$bus" '$1 == b && $2 == "nominal_bitrate" { print $3 }' "$work/buses")
  want_data=$(awk -v b="$bus" '$1 == b && $2 == "data_bitrate" { print $3 }' "$work/buses")
  [ "$(rate "$(sed -n 's/^BitRate=//p' "$file")")" = "$want_nominal" ] || fail "$file: BitRate is not $bus's $want_nominal"
  if [ "$want_fd" = true ]; then
    grep -qx 'FDMode=yes' "$file" || fail "$file: $bus is CAN FD, no FDMode=yes"
    [ "$(rate "$(sed -n 's/^DataBitRate=//p' "$file")")" = "$want_data" ] || fail "$file: DataBitRate is not $bus's $want_data"
  fi
  buses=$((buses + 1))
done
echo "FIGURE deb.networkd_examples_checked $buses count"

# ---- 4. the example plugin against the installed SDK ----
example=$root/usr/share/doc/legd/examples/stand_hold
generator=(); command -v ninja >/dev/null && generator=(-G Ninja)
cmake -S "$example" -B "$work/example" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$root/usr" >"$work/example.log" 2>&1 || { cat "$work/example.log" >&2; fail "cmake of the example"; }
grep -q "^legd_DIR:PATH=$root/usr/$arch_cmake\$" "$work/example/CMakeCache.txt" ||
  fail "the example did not find the installed SDK: $(grep legd_DIR "$work/example/CMakeCache.txt")"
cmake --build "$work/example" >>"$work/example.log" 2>&1 || { cat "$work/example.log" >&2; fail "the example does not build"; }
plugin=$work/example/libstand_hold.so
[ -f "$plugin" ] || fail "no $plugin"
exported=$(nm -D --defined-only "$plugin" | awk '{ print $3 }' | grep -v '^$')
[ "$exported" = "legd_controller_entry" ] || fail "the example exports more than its entry point: $exported"
echo "FIGURE deb.example_plugin_built 1 bool"
# legd-scenario (installed) hosts it: the installed stand scenario, short, the robot on its feet.
"$bin/legd-scenario" --short --plugin "$plugin" --plugin-config "$example/stand_hold.yaml" \
  --output-dir "$work/scenario" "$root/usr/share/legd/scenarios/stand.yaml" >"$work/scenario.out" 2>&1 ||
  { cat "$work/scenario.out" >&2; fail "legd-scenario with the example plugin"; }
grep -q 'FIGURE stand.fall 0 bool' "$work/scenario.out" || { cat "$work/scenario.out" >&2; fail "the example plugin let the robot fall"; }
grep -q 'plugin stand_hold 0.1.0' "$work/scenario.out" || fail "legd-scenario did not run stand_hold"

# ---- 5. the installed daemon over vcan ----
"$src/tools/vcan-run" -n 4 --timeout 840 -- "$src/tests/install/deb_vcan.sh" "$root" "$plugin" "$src" "$work/vcan"
rc=$?
[ "$rc" -eq 0 ] || fail "the installed daemon over vcan (status $rc)"
echo "$test_name: PASS: the .deb builds, verifies, and its daemon, config, plugin and SDK work where installed"
