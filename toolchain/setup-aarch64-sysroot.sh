#!/usr/bin/env bash
# Sets up the aarch64 cross build: Debian's cross compiler and qemu-user on the host, and a sysroot
# of Debian arm64 packages in ~/.cache/tandem/sysroot-aarch64 (or $TANDEM_AARCH64_SYSROOT), which
# toolchain/aarch64-linux-gnu.cmake builds against. It lives outside the checkout so that every
# clone on the machine shares one sysroot, made once.
#   toolchain/setup-aarch64-sysroot.sh           set up, or do nothing when already up to date
#   toolchain/setup-aarch64-sysroot.sh --force   rebuild the sysroot (refreshes the package lists)
#
# The sysroot holds libc6-dev, libstdc++-12-dev and every -dev package that toolchain/install-deps.sh
# installs on the host, with their whole dependency closure. It is made without touching the host's
# dpkg database (no `dpkg --add-architecture`): a private apt state (.apt-arm64 beside the sysroot: its own
# lists, empty status, .deb cache, architecture arm64) reads the host's own apt sources, resolves
# and downloads the closure, and `dpkg-deb -x` unpacks each package. Absolute symlinks are made
# relative so that they resolve inside the sysroot. It also records each package's `shlibs`, from
# which CPack writes the Depends of the arm64 .deb (toolchain/cmake/TandemPackaging.cmake).
set -euo pipefail

repo=$(cd "$(dirname "$0")/.." && pwd)
sysroot=${TANDEM_AARCH64_SYSROOT:-${XDG_CACHE_HOME:-${HOME}/.cache}/tandem/sysroot-aarch64}
aptdir=$(dirname "${sysroot}")/.apt-arm64
force=0
[ "${1:-}" = --force ] && force=1

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)

# 1. Host tools: the cross compiler and user-mode emulation for ctest.
host_packages=(crossbuild-essential-arm64 qemu-user)
missing=()
for p in "${host_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi

# 2. What the sysroot holds: the target's C and C++ runtime for development, the host's -dev list
# (so that a library added to install-deps.sh reaches the cross build without a second list), and
# what tests load at run time under qemu: umockdev's arm64 preload (in the umockdev package).
# The host's compiler runtimes (clang's libFuzzer and sanitizers, for the fuzz preset) are not the
# box's libraries and stay out.
mapfile -t dev_packages < <("${repo}/toolchain/install-deps.sh" --list | grep -- '-dev$' |
  grep -v -- '^libclang-rt-' | sort -u)
packages=(libc6-dev libstdc++-12-dev umockdev "${dev_packages[@]}")

stamp_file=${sysroot}/.tandem-sysroot
stamp=$( { printf '%s\n' "${packages[@]}"; cat "$0"; } | sha256sum | cut -d' ' -f1)
if ((!force)) && [ -f "${stamp_file}" ] && [ "$(cat "${stamp_file}")" = "${stamp}" ]; then
  echo "setup-aarch64-sysroot: ${sysroot} is up to date (${#packages[@]} packages and their dependencies)"
  exit 0
fi

start=${SECONDS}
echo "setup-aarch64-sysroot: building ${sysroot} from ${#packages[@]} packages and their dependencies"

# 3. Private apt state: the host's sources, architecture arm64, nothing installed.
mkdir -p "${aptdir}"/{lists/partial,cache/archives/partial,preferences.d}
: > "${aptdir}/status"
cat > "${aptdir}/apt.conf" <<EOF
APT::Architecture "arm64";
APT::Architectures { "arm64"; };
APT::Install-Recommends "false";
APT::Sandbox::User "root";
Acquire::Languages "none";
Dir::State "${aptdir}";
Dir::State::Lists "${aptdir}/lists";
Dir::State::status "${aptdir}/status";
Dir::Cache "${aptdir}/cache";
Dir::Etc::Preferences "/dev/null";
Dir::Etc::PreferencesParts "${aptdir}/preferences.d";
EOF
export APT_CONFIG=${aptdir}/apt.conf
apt-get -q update
# The closure as apt resolves it on an empty arm64 system: one line per package, "name version".
closure=$(apt-get -s install "${packages[@]}" | awk '/^Inst /{ gsub(/[()]/, "", $3); print $2, $3 }')
apt-get -q -y -d install "${packages[@]}" >/dev/null

# 4. Unpack into a fresh folder, then swap it in, so that an interrupted run leaves no half sysroot.
new=${sysroot}.new
rm -rf "${new}"
mkdir -p "${new}/.tandem"
: > "${new}/.tandem/shlibs"
while read -r name version; do
  deb=${aptdir}/cache/archives/${name}_${version//:/%3a}_arm64.deb
  [ -f "${deb}" ] || deb=${aptdir}/cache/archives/${name}_${version//:/%3a}_all.deb
  dpkg-deb -x "${deb}" "${new}"
  dpkg-deb -I "${deb}" shlibs 2>/dev/null | grep -v '^udeb:' >> "${new}/.tandem/shlibs" || true
  echo "${name} ${version}" >> "${new}/.tandem/packages"
done <<< "${closure}"

# Absolute links (libz.so -> /lib/aarch64-linux-gnu/libz.so.1.2.13) would point into the host.
while IFS= read -r -d '' link; do
  target=$(readlink "${link}")
  if [[ ${target} == /* ]]; then
    ln -sfn "$(realpath -m -s --relative-to="$(dirname "${link}")" "${new}${target}")" "${link}"
  fi
done < <(find "${new}" -type l -print0)

# A test's std::system() starts /bin/sh, which qemu-user looks for in the sysroot first; an arm64
# shell could not be started (there is no binfmt_misc), so the host's must answer.
rm -f "${new}/bin/sh" "${new}/usr/bin/sh"

echo "${stamp}" > "${new}/.tandem-sysroot"
rm -rf "${sysroot}"
mv "${new}" "${sysroot}"
echo "setup-aarch64-sysroot: $(wc -l < "${sysroot}/.tandem/packages") packages unpacked," \
  "$(du -sh "${sysroot}" | cut -f1), in $((SECONDS - start)) s"
