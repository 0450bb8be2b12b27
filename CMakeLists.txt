cmake_minimum_required(VERSION 3.25)
project(tandem VERSION 0.1.0 LANGUAGES CXX)

# The firmware is C++23 (std::expected). No network access at configure time: every dependency
# comes from the system (toolchain/install-deps.sh) or the sysroot of a cross build.
set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TANDEM_WERROR "Treat warnings as errors" OFF)
option(TANDEM_BUILD_TESTS "Build tests and benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/toolchain/cmake)
include(TandemWarnings)
include(TandemCompilerCache)
include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)

# One library per room; the link graph encodes DESIGN.md's arrows:
#   firmware -> {drivers, display} -> core -> (std, Eigen)
add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(display)
add_subdirectory(firmware)
add_subdirectory(systemd)

if(TANDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Packaging: `cpack -G DEB` (toolchain/cmake/TandemPackaging.cmake).
include(TandemPackaging)
