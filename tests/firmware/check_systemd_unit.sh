#!/bin/sh
# The service unit under systemd's own checks: `systemd-analyze verify` (syntax, directives,
# the executable) and `systemd-analyze security --offline=yes` (the exposure rating, required to
# stay at or under THRESHOLD tenths). Skipped, saying so, where systemd-analyze is absent (77).
#   check_systemd_unit.sh UNIT TANDEM_BINARY THRESHOLD
set -eu
unit=$1 binary=$2 threshold=$3
if ! command -v systemd-analyze >/dev/null 2>&1; then
  echo "skipped: systemd-analyze is not installed here"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# The installed unit starts /usr/bin/tandem; verify checks that the executable exists, so the
# copy under test starts the binary just built.
sed "s|/usr/bin/tandem|$binary|" "$unit" > "$dir/tandem.service"
cd "$dir"
out=$(systemd-analyze verify ./tandem.service 2>&1) || { echo "$out"; echo "verify failed"; exit 1; }
if [ -n "$out" ]; then echo "$out"; echo "verify reported problems"; exit 1; fi
echo "systemd-analyze verify: clean"
if ! systemd-analyze security --offline=yes ./tandem.service > security.txt 2>&1; then
  if grep -q "unrecognized option" security.txt; then
    echo "skipped: this systemd-analyze has no --offline (systemd < 250)"; exit 77
  fi
fi
grep "Overall exposure level" security.txt
systemd-analyze security --offline=yes --threshold="$threshold" ./tandem.service > /dev/null 2>&1 || {
  echo "exposure above $threshold tenths:"; grep '✗' security.txt; exit 1; }
