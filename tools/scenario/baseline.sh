#!/usr/bin/env bash
# tools/scenario/baseline.sh [--short] [--jobs N] [--plugin FILE] OUT
# Runs every scenario and sweep of issues 11 and 12 (walk_grid, push_walk, payload_walk,
# walk_long, ice, ice_mu03, slope_up, slope_down, friction_sweep) in full (or --short),
# each writing into OUT/<name>/, and collects their FIGURE and PASS/FAIL lines in
# OUT/figures.txt: the numbers of docs/results.md ("Envelope and terrain"). Exit status 0
# whether or not the scenarios pass (they are measured, not judged here); 2 on bad usage.
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${LEGD_SCENARIO:-$root/build/tools/scenario/legd-scenario}"
args=()
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --short) args+=(--short); shift ;;
    --jobs|--plugin) [ $# -ge 2 ] || { echo "usage: $0 [--short] [--jobs N] [--plugin FILE] OUT" >&2; exit 2; }
                     args+=("$1" "$2"); shift 2 ;;
    -*) echo "usage: $0 [--short] [--jobs N] [--plugin FILE] OUT" >&2; exit 2 ;;
    *) out="$1"; shift ;;
  esac
done
[ -n "$out" ] || { echo "usage: $0 [--short] [--jobs N] [--plugin FILE] OUT" >&2; exit 2; }
[ -x "$bin" ] || { echo "$0: $bin not built (cmake --build build --target legd-scenario impedance_qp)" >&2; exit 2; }
mkdir -p "$out"
: > "$out/figures.txt"
for name in walk_grid push_walk payload_walk walk_long ice ice_mu03 slope_up slope_down friction_sweep; do
  mkdir -p "$out/$name"
  start=$(date +%s)
  LEGD_SOURCE_DIR="$root" "$bin" "$root/tools/scenario/scenarios/$name.yaml" "${args[@]}" --output-dir "$out/$name" \
    > "$out/$name/stdout.txt" 2>&1
  status=$?
  echo "# $name: exit $status, $(( $(date +%s) - start )) s" >> "$out/figures.txt"
  grep -E '^(FIGURE|PASS|FAIL|ERROR) ' "$out/$name/stdout.txt" >> "$out/figures.txt"
done
echo "figures: $out/figures.txt"
