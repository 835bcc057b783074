#!/usr/bin/env bash
# legd's quick-start entry point. Each command installs what is missing (Debian
# packages, as root) and builds first.
#
#   ./legd.sh sim           the main job: the daemon drives the simulated robot
#   ./legd.sh test          build and run every test (the soak's CI size included)
#   ./legd.sh test --all    that, then the extra configurations: ASan+UBSan with the
#                           fuzzers, and TSan (CI runs exactly this)
#   ./legd.sh test --asan   only the ASan+UBSan build: its tests and the fuzzers
#   ./legd.sh test --tsan   only the TSan build: the tests with threads
#   ./legd.sh build         install dependencies and build only
#
# Environment: BUILD_DIR (default build; the extra configurations build in BUILD_DIR-asan
# and BUILD_DIR-tsan), JOBS (default nproc), LEGD_WERROR (ON in CI). Arguments after the
# flags go to ctest (e.g. ./legd.sh test -L vcan). Each job ends with FIGURE lines of its
# build and test time.
set -euo pipefail
cd "$(dirname "$0")"
root=$(pwd)
build_dir=${BUILD_DIR:-$root/build}
jobs=${JOBS:-$(nproc)}
werror=${LEGD_WERROR:-OFF}
[ "${CI:-}" = "true" ] && werror=ON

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
  TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1} \
  LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0} \
    ctest --test-dir "$dir" --output-on-failure -j "$jobs" -L 'sanitize|fuzz'
  figure "$name" test_seconds "$t1" "$(now)"
}

cmd=${1:-}
case "$cmd" in
  build)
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
      echo "legd.sh: ctest arguments ('$*') go with the main job alone, not with --all/--asan/--tsan" >&2
      exit 2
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
    build
    exec "$root/tools/sim-main.sh" "$build_dir" "${@:2}"
    ;;
  *)
    sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'
    [ -z "$cmd" ] && exit 0
    echo "unknown command '$cmd'" >&2
    exit 2
    ;;
esac
