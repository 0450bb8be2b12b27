# Tests in tiers (DESIGN.md "Tests"), each a CTest label so that `ctest -L <tier>` runs it:
#   unit      core formulas, edge cases and the paper's claims
#   protocol  the Kinect protocol on byte fixtures
#   usb       the libusb driver against the umockdev fake Kinect
#   display   the renderer off-screen
#   firmware  commands and the whole loop on virtual and replayed sensors
#   simulation grading end to end on simulated people doing every exercise (slow)
#   firmware-endtoend  the whole kiosk from idle to result over thousands of frames (slow; part
#             of the firmware tier, since `-L firmware` is a regular expression)
#   fuzz      decoders on hostile input (a deterministic mutation driver)
#   data      real recordings from TANDEM_SHARED_DATA (skipped, visibly, when absent)
#
# Strict tiers: a test that cannot run its tier here (no off-screen EGL, no umockdev, ...) calls
# TANDEM_SKIP_OR_FAIL("<label>", reason) from support/tier_skip.hpp (link tandem_tier_skip). It
# skips with the reason, unless the environment variable TANDEM_REQUIRE_TIERS, a comma-separated
# list of labels (e.g. TANDEM_REQUIRE_TIERS=display,usb), names the label: then the test fails
# with that reason. CI sets it where a tier must run, so a broken environment reads as a failure.

#   store     session database, profiles, export, signed routine import
#   powercut  the database and the routine library under SIGKILL at random moments (slow)
find_package(GTest REQUIRED)
include(GoogleTest)

# The allocation counter replaces the global operator new and malloc of a test binary.
add_library(tandem_alloc_counter STATIC support/alloc_counter.cpp)
target_include_directories(tandem_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
tandem_warnings(tandem_alloc_counter)

# TANDEM_SKIP_OR_FAIL (header only; see the strict tiers above).
add_library(tandem_tier_skip INTERFACE)
target_include_directories(tandem_tier_skip INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)

# Under emulation (the aarch64 cross build: ctest runs each test through qemu-user) the tiers run:
# a test's LD_PRELOAD reaches the emulated program, whose loader takes the sysroot's arm64 umockdev
# preload, and EGL runs on the sysroot's Mesa llvmpipe. A tier that cannot run there is named in
# TANDEM_EMULATION_SKIP_LABELS, with its reason in TANDEM_EMULATION_SKIP_WHY_<label>: its binaries
# are still built, and it registers one test that ctest counts as skipped and that prints why.
set(TANDEM_EMULATION_SKIP_LABELS "" CACHE STRING "Test labels skipped under qemu-user")

# tandem_emulation_skip(NAME LABEL SKIPPED_VAR): registers that skip where it applies.
function(tandem_emulation_skip name label skipped_var)
  set(${skipped_var} FALSE PARENT_SCOPE)
  if(CMAKE_CROSSCOMPILING AND label IN_LIST TANDEM_EMULATION_SKIP_LABELS)
    if(NOT DEFINED TANDEM_EMULATION_SKIP_WHY_${label})
      message(FATAL_ERROR "Label ${label} is skipped under emulation: set TANDEM_EMULATION_SKIP_WHY_${label}")
    endif()
    add_test(NAME ${name}.emulation_skip
      COMMAND sh -c "echo 'skipped under emulation: ${TANDEM_EMULATION_SKIP_WHY_${label}}'; exit 77")
    set_tests_properties(${name}.emulation_skip PROPERTIES LABELS ${label} SKIP_RETURN_CODE 77)
    set(${skipped_var} TRUE PARENT_SCOPE)
  endif()
endfunction()

# TANDEM_TARGET_LAUNCHER: what a test's shell command puts before a target program it runs: empty
# natively, "qemu-aarch64 -L <sysroot> " under emulation, where a program that the emulated test
# starts is not emulated by itself (no binfmt_misc here; the shell it starts is the host's).
set(TANDEM_TARGET_LAUNCHER "")
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " TANDEM_TARGET_LAUNCHER)
  string(APPEND TANDEM_TARGET_LAUNCHER " ")
endif()

# tandem_test(NAME LABEL SOURCES... LIBS...)
function(tandem_test name label)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/support)
  tandem_warnings(${name})
  tandem_emulation_skip(${name} ${label} skipped)
  if(skipped)
    return()
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${label} ENVIRONMENT "${T_ENVIRONMENT}")
endfunction()

set(TANDEM_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real recordings for the data tier (never committed; tests skip when absent)")

add_subdirectory(unit)
add_subdirectory(firmware)
add_subdirectory(fuzz)
add_subdirectory(drivers)
add_subdirectory(usb)  # after drivers: its kinect_usb_test() and fake Kinect
add_subdirectory(bench)
add_subdirectory(display)
add_subdirectory(virtual)
add_subdirectory(store)
