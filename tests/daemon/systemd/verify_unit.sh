#!/usr/bin/env bash
# Checks systemd/legd.service with systemd-analyze verify, with ExecStart pointed at the
# legd binary of this build (the installed path does not exist on a build machine).
set -euo pipefail
unit=$1
legd=$2
command -v systemd-analyze >/dev/null || { echo "systemd-analyze not installed: skipped"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s|^ExecStart=/usr/local/bin/legd |ExecStart=$legd |" "$unit" >"$tmp/legd.service"
grep -q "^ExecStart=$legd " "$tmp/legd.service" || { echo "ExecStart line not found in $unit"; exit 1; }
grep -q '^Type=notify$' "$tmp/legd.service" || { echo "$unit: Type=notify expected"; exit 1; }
grep -q '^WatchdogSec=' "$tmp/legd.service" || { echo "$unit: WatchdogSec expected"; exit 1; }
# User=legd may not exist here: verify reports that as a warning on stderr, not an error.
out=$(systemd-analyze verify "$tmp/legd.service" 2>&1) || { echo "$out"; exit 1; }
if echo "$out" | grep -v -e "legd.*user" -e "Failed to resolve user" -e "^$" | grep -qi -e error -e "unknown" -e "invalid"; then
  echo "$out"; exit 1
fi
echo "$out"
echo "legd.service verified"
