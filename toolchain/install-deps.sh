#!/usr/bin/env bash
# Installs every Debian package that building, running and testing Tandem needs on a Debian 12
# machine. Idempotent: packages already present are left as they are.
#   toolchain/install-deps.sh            host build, tests, benchmarks
#   toolchain/install-deps.sh --list     print the packages, one a line (the aarch64 sysroot takes
#                                        every -dev among them: toolchain/setup-aarch64-sysroot.sh)
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config git ccache
  # core
  libeigen3-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # drivers: Kinect over libusb, its emulation, buttons
  libusb-1.0-0-dev umockdev libumockdev-dev libgpiod-dev
  # display: GLES2 through EGL on GBM/KMS or off-screen (Mesa llvmpipe), text, PNG
  libegl-dev libgles-dev libgbm-dev libdrm-dev libegl-mesa0 libgl1-mesa-dri
  libfreetype-dev libpng-dev fonts-dejavu-core
  # firmware: sessions, signatures, service manager
  libsqlite3-dev libsodium-dev libsystemd-dev
  # firmware: configuration
  libtomlplusplus-dev
  # firmware: the command line
  libcli11-dev
  # firmware: spoken cues, offline (espeak-ng's library, its voice data) through ALSA
  libespeak-ng-dev espeak-ng-data libasound2-dev
  # fuzzing: libFuzzer through clang 19 (C++23 std::expected; tests/fuzz/run-libfuzzer.sh)
  clang-19 libclang-rt-19-dev
)

if [ "${1:-}" = --list ]; then printf '%s\n' "${packages[@]}"; exit 0; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"
