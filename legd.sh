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
  test [--all|--asan|--tsan] [CTEST-ARGS...]
                   build and run every test (the soak's CI size included);
                   --all: then the extra configurations, ASan+UBSan with the
                   fuzzers and TSan (CI runs exactly `test --all`); --asan, --tsan:
                   only that configuration (docs/testing.md)
  build            install dependencies and build only

Options:
  -h, --help       print this help and exit
  --version        print the version and exit

Environment: BUILD_DIR (default build; the extra configurations build in BUILD_DIR-asan
and BUILD_DIR-tsan), JOBS (default nproc), LEGD_WERROR (ON in CI). Each test job ends
with FIGURE lines of its build and test time.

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

now() { date +%s; }
figure() { echo "FIGURE ci.$1.$2 $(($4 - $3)) s"; }

build() {
  "$root/tools/install-deps.sh"
  local t0
  t0=$(now)
  # -U: a build directory narrowed to some components (LEGD_COMPONENTS) builds all again.
  cmake -S "$root" -B "$build_dir" -G Ninja -U LEGD_COMPONENTS -DCMAKE_BUILD_TYPE=Release -DLEGD_WERROR="$werror"
  cmake --build "$build_dir" -j "$jobs"
  figure main build_seconds "$t0" "$(now)"
}

# The main job: the Release build and every test of it.
main_tests() {
  local t0
  t0=$(now)
  ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "$@"
  figure main test_seconds "$t0" "$(now)"
}

# A sanitizer job (docs/testing.md, "Sanitizers and fuzzers"): clang, LEGD_SANITIZE=$2,
# only the tests that configuration selects (label sanitize) and, with ASan, the fuzzers
# (label fuzz). Sanitizer reports stop the test that made them.
sanitizer_job() {
  local name=$1 sanitize=$2 dir=$build_dir-$1 t0 t1
  shift 2
  t0=$(now)
  cmake -S "$root" -B "$dir" -G Ninja -U LEGD_COMPONENTS -DCMAKE_BUILD_TYPE=Release -DLEGD_WERROR="$werror" \
        -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DLEGD_BUILD_BENCH=OFF \
        -DLEGD_SANITIZE="$sanitize" "$@"
  cmake --build "$dir" -j "$jobs" --target legd_sanitizer_tests
  t1=$(now)
  figure "$name" build_seconds "$t0" "$t1"
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:check_initialization_order=1:strict_init_order=1} \
  UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
  TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$root/tests/sanitizer/tsan.supp} \
  LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0} \
    ctest --test-dir "$dir" --output-on-failure -j "$jobs" -L 'sanitize|fuzz'
  figure "$name" test_seconds "$t1" "$(now)"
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
    shift
    main=1 asan=0 tsan=0
    while [ $# -gt 0 ]; do
      case "$1" in
        --all) asan=1 tsan=1 ;;
        --asan) main=0 asan=1 ;;
        --tsan) main=0 tsan=1 ;;
        *) break ;;
      esac
      shift
    done
    if [ "$asan$tsan" != 00 ] && [ $# -gt 0 ]; then
      usage_error "ctest arguments ('$*') go with the main job alone, not with --all/--asan/--tsan"
    fi
    t_all=$(now)
    if [ "$main" = 1 ]; then
      build
      main_tests "$@"
    else
      "$root/tools/install-deps.sh"
    fi
    [ "$asan" = 1 ] && sanitizer_job asan address,undefined -DLEGD_FUZZ=ON
    [ "$tsan" = 1 ] && sanitizer_job tsan thread
    figure all seconds "$t_all" "$(now)"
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
