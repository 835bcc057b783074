#!/usr/bin/env bash
# legd's quick-start entry point. Each command installs what is missing (Debian
# packages, as root) and builds first. docs/cli.md: the convention it follows.
set -euo pipefail
cd "$(dirname "$0")"
root=$(pwd)
build_dir=${BUILD_DIR:-$root/build}
jobs=${JOBS:-$(nproc)}
werror=${LEGD_WERROR:-OFF}
[ "${CI:-}" = "true" ] && werror=ON

usage() {
  cat <<'EOF'
Usage: ./legd.sh [-h|--help] [--version] COMMAND [ARGS...]
legd's quick start: each command installs the Debian packages it is missing (as root)
and builds first.

Commands:
  sim [--distance M] [--vx M/S]
                   the main job: the daemon drives the simulated robot over vcan
                   (stand up, walk M metres, default 1, at M/S, default 0.1, sit);
                   progress every few seconds, outputs in build/run-<time>/
  test [CTEST-ARGS...]
                   build and run every test (CI runs exactly this)
  build            install dependencies and build only

Options:
  -h, --help       print this help and exit
  --version        print the version and exit

Environment: BUILD_DIR (default build), JOBS (default nproc), LEGD_WERROR (ON in CI).

Exit status:
  0  success
  1  failure (a build, a test or the mission failed)
  2  usage error
EOF
}

usage_error() {
  printf 'legd.sh: error: %s\nRun with --help for more information.\n' "$*" >&2
  exit 2
}

version() {
  local v
  v=$(sed -n 's/^project(legd VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")
  echo "legd.sh (legd) $v"
}

build() {
  "$root/tools/install-deps.sh"
  # -U: a build directory narrowed to some components (LEGD_COMPONENTS) builds all again.
  cmake -S "$root" -B "$build_dir" -G Ninja -U LEGD_COMPONENTS -DCMAKE_BUILD_TYPE=Release -DLEGD_WERROR="$werror"
  cmake --build "$build_dir" -j "$jobs"
}

cmd=${1:-}
case "$cmd" in
  -h|--help)
    usage
    ;;
  --version)
    version
    ;;
  build)
    [ $# -eq 1 ] || usage_error "build takes no arguments"
    build
    ;;
  test)
    build
    ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${@:2}"
    ;;
  sim)
    # The mission's arguments are checked before the (long) build.
    "$root/tools/sim-main.sh" --check "${@:2}"
    case " ${*:2} " in *" -h "*|*" --help "*|*" --version "*) exec "$root/tools/sim-main.sh" "${@:2}" ;; esac
    build
    exec "$root/tools/sim-main.sh" "${@:2}" "$build_dir"
    ;;
  "")
    usage >&2
    usage_error "no command given"
    ;;
  -*)
    usage_error "unknown option '$cmd'"
    ;;
  *)
    usage_error "unknown command '$cmd' (sim, test, build)"
    ;;
esac
