#!/usr/bin/env bash
# legd's quick-start entry point. Each command installs what is missing (Debian
# packages, as root) and builds first.
#
#   ./legd.sh sim     the main job: the daemon drives the simulated robot
#   ./legd.sh test    build and run every test (CI runs exactly this)
#   ./legd.sh build   install dependencies and build only
#
# Environment: BUILD_DIR (default build), JOBS (default nproc), LEGD_WERROR (ON in CI).
set -euo pipefail
cd "$(dirname "$0")"
root=$(pwd)
build_dir=${BUILD_DIR:-$root/build}
jobs=${JOBS:-$(nproc)}
werror=${LEGD_WERROR:-OFF}
[ "${CI:-}" = "true" ] && werror=ON

build() {
  "$root/tools/install-deps.sh"
  # -U: a build directory narrowed to some components (LEGD_COMPONENTS) builds all again.
  cmake -S "$root" -B "$build_dir" -G Ninja -U LEGD_COMPONENTS -DCMAKE_BUILD_TYPE=Release -DLEGD_WERROR="$werror"
  cmake --build "$build_dir" -j "$jobs"
}

cmd=${1:-}
case "$cmd" in
  build)
    build
    ;;
  test)
    build
    ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${@:2}"
    ;;
  sim)
    build
    exec "$root/tools/sim-main.sh" "$build_dir" "${@:2}"
    ;;
  *)
    sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
    [ -z "$cmd" ] && exit 0
    echo "unknown command '$cmd'" >&2
    exit 2
    ;;
esac
