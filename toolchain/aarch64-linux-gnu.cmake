# Cross build for the box (aarch64: Raspberry Pi 4/5, Rockchip RK3399/RK3588 class boards on Debian 12)
# with Debian's cross compiler (crossbuild-essential-arm64) against a sysroot of Debian arm64
# packages made by toolchain/setup-aarch64-sysroot.sh. Tests run under qemu-aarch64 (qemu-user).
# Used by the `aarch64` presets; the sysroot may live elsewhere: TANDEM_AARCH64_SYSROOT=dir.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

if(DEFINED ENV{TANDEM_AARCH64_SYSROOT})
  set(_tandem_sysroot "$ENV{TANDEM_AARCH64_SYSROOT}")
elseif(DEFINED ENV{XDG_CACHE_HOME})
  set(_tandem_sysroot "$ENV{XDG_CACHE_HOME}/tandem/sysroot-aarch64")
else()
  set(_tandem_sysroot "$ENV{HOME}/.cache/tandem/sysroot-aarch64")
endif()
if(NOT EXISTS "${_tandem_sysroot}/.tandem-sysroot")
  message(FATAL_ERROR "No aarch64 sysroot at ${_tandem_sysroot}: run toolchain/setup-aarch64-sysroot.sh")
endif()
set(CMAKE_SYSROOT "${_tandem_sysroot}")

# Find libraries, headers and CMake packages in the sysroot only, so that no host (amd64) library
# can leak into the link; programs (pkg-config, the emulator) come from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# The host's pkg-config reads the sysroot's .pc files only, and prefixes their paths with it.
set(ENV{PKG_CONFIG_PATH} "")
set(ENV{PKG_CONFIG_LIBDIR} "${_tandem_sysroot}/usr/lib/aarch64-linux-gnu/pkgconfig:${_tandem_sysroot}/usr/lib/pkgconfig:${_tandem_sysroot}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${_tandem_sysroot}")

# ctest, gtest_discover_tests and add_custom_command run target programs through qemu-user, which
# takes the dynamic loader and shared libraries from the sysroot.
find_program(TANDEM_QEMU_AARCH64 qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${TANDEM_QEMU_AARCH64};-L;${_tandem_sysroot}")

# Code generation: the armv8-a baseline (NEON/ASIMD is part of it, so the vectoriser uses it with
# no flag), tuned for the Cortex-A72 (Pi 4, RK3399) without using anything the A53 or A76 lacks.
# -mcpu=cortex-a76 would add armv8.2 instructions (dot product, fp16) that a Pi 4 cannot run.
set(CMAKE_C_FLAGS_INIT "-mtune=cortex-a72")
set(CMAKE_CXX_FLAGS_INIT "-mtune=cortex-a72")
