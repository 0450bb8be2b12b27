#!/bin/sh
# systemd/tandem-stick mounts a stick only as vfat or exfat (-t), never as whatever file system
# the stick claims: run with a stand-in mount on PATH that records its arguments and refuses.
set -eu
script="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat >"$dir/mount" <<'STUB'
#!/bin/sh
echo "$*" >>"$(dirname "$0")/calls"
exit 32
STUB
chmod +x "$dir/mount"
PATH="$dir:$PATH" RUNTIME_DIRECTORY="$dir/mnt" sh "$script" /dev/sdz1 >/dev/null 2>&1 || true
[ -s "$dir/calls" ] || { echo "the script never mounted"; exit 1; }
if grep -v -- '-t vfat,exfat ' "$dir/calls"; then
  echo "a mount without -t vfat,exfat (above)"
  exit 1
fi
echo "every mount named -t vfat,exfat: $(wc -l <"$dir/calls") calls"
