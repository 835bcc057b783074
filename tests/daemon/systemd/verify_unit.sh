#!/usr/bin/env bash
# Checks the unit legd installs (built from systemd/legd.service.in) with
# systemd-analyze verify, its ExecStart pointed at the legd binary of this build (the
# installed path need not exist on a build machine) and man looking in this build's man
# pages (the unit's Documentation=man:legd(1)). The packaged unit in a scratch root is
# checked by tests/install/deb_test.sh.
#   verify_unit.sh UNIT LEGD_BINARY INSTALLED_BINDIR MAN_DIR
set -euo pipefail
unit=$1
legd=$2
bindir=$3
man=$4
command -v systemd-analyze >/dev/null || { echo "systemd-analyze not installed: skipped"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed "s|^ExecStart=$bindir/legd |ExecStart=$legd |" "$unit" >"$tmp/legd.service"
grep -q "^ExecStart=$legd " "$tmp/legd.service" || { echo "ExecStart=$bindir/legd not found in $unit"; exit 1; }
grep -q '^Type=notify$' "$tmp/legd.service" || { echo "$unit: Type=notify expected"; exit 1; }
grep -q '^WatchdogSec=' "$tmp/legd.service" || { echo "$unit: WatchdogSec expected"; exit 1; }
grep -q '^User=legd$' "$tmp/legd.service" || { echo "$unit: User=legd expected (not root)"; exit 1; }
mkdir -p "$tmp/man/man1"
cp "$man"/*.1 "$tmp/man/man1/" 2>/dev/null || true
# User=legd may not exist here: verify reports that as a warning on stderr, not an error.
out=$(MANPATH="$tmp/man" systemd-analyze verify "$tmp/legd.service" 2>&1) || { echo "$out"; exit 1; }
if echo "$out" | grep -v -e "legd.*user" -e "Failed to resolve user" -e "^$" | grep -qi -e error -e "unknown" -e "invalid" -e "failed"; then
  echo "$out"; exit 1
fi
echo "$out"
echo "legd.service verified"
