# Kinect driver tests: the protocol on byte fixtures (label protocol).
tandem_test(test_kinect_protocol protocol
  SOURCES kinect_protocol_test.cpp
  LIBS tandem::kinect tandem_alloc_counter)
# Sibling pairing and model rules on plain values (no USB).
tandem_test(test_kinect_pairing protocol
  SOURCES kinect_pairing_test.cpp
  LIBS tandem::kinect)

# The libusb transport against the fake Kinect (label usb). Each test runs in its own process with
# umockdev's preload: natively through umockdev-wrapper (via umockdev-run.sh, which also lets ASan
# accept the preload order), set as CROSSCOMPILING_EMULATOR so that gtest_discover_tests prefixes
# both the listing and every test with it; under qemu-user (aarch64) with LD_PRELOAD in the test's
# environment, which reaches the emulated program (tests/CMakeLists.txt). Without umockdev the
# tests report SKIPPED (GTEST_SKIP, matched below), never a silent pass.
pkg_check_modules(UMOCKDEV REQUIRED IMPORTED_TARGET umockdev-1.0)
find_package(PNG REQUIRED)
find_program(UMOCKDEV_WRAPPER umockdev-wrapper)
if(UMOCKDEV_WRAPPER AND NOT CMAKE_CROSSCOMPILING)
  set(UMOCKDEV_RUN ${CMAKE_CURRENT_BINARY_DIR}/umockdev-run.sh)
  configure_file(umockdev-run.sh.in ${UMOCKDEV_RUN} @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                     WORLD_READ WORLD_EXECUTE)
elseif(NOT CMAKE_CROSSCOMPILING)
  # TANDEM_REQUIRE_TIERS (e.g. "usb,display", set by CI): a named tier must run, not skip.
  string(REPLACE "," ";" required_tiers "$ENV{TANDEM_REQUIRE_TIERS}")
  if("usb" IN_LIST required_tiers)
    message(FATAL_ERROR "umockdev-wrapper not found, and TANDEM_REQUIRE_TIERS requires the usb "
      "tier: install the umockdev package (toolchain/install-deps.sh)")
  endif()
  message(WARNING "umockdev-wrapper not found: the usb tests will be skipped")
endif()

# kinect_usb_test(NAME SOURCES... LIBS... [TIMEOUT seconds]); also used by tests/usb.
set(UMOCKDEV_RUN ${UMOCKDEV_RUN} PARENT_SCOPE)
function(kinect_usb_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 60)
  endif()
  add_executable(${name} ${T_SOURCES} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/fake_kinect.cpp)
  target_link_libraries(${name} PRIVATE ${T_LIBS} PkgConfig::UMOCKDEV GTest::gtest
    GTest::gtest_main)
  tandem_warnings(${name})
  tandem_emulation_skip(${name} usb skipped)
  if(skipped)
    return()
  endif()
  set(env "")
  if(CMAKE_CROSSCOMPILING)
    set(env "LD_PRELOAD=libumockdev-preload.so.0")
  elseif(UMOCKDEV_RUN)
    set_target_properties(${name} PROPERTIES CROSSCOMPILING_EMULATOR ${UMOCKDEV_RUN})
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS usb SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" TIMEOUT ${T_TIMEOUT}
               ENVIRONMENT "${env}")
endfunction()

kinect_usb_test(test_kinect_usb SOURCES kinect_usb_test.cpp LIBS tandem::kinect_usb)
# Unplugs at any moment, slow cancels, refused resubmissions, replacement, counters exact.
kinect_usb_test(test_kinect_usb_recovery SOURCES kinect_usb_recovery_test.cpp
  LIBS tandem::kinect_usb)
# No heap allocation on the USB event thread while streaming (own binary: the counter replaces
# malloc).
kinect_usb_test(test_kinect_usb_alloc SOURCES kinect_usb_alloc_test.cpp
  LIBS tandem::kinect_usb tandem_alloc_counter)
# `tandem sensors` end to end on the same fake.
kinect_usb_test(test_sensors_command SOURCES sensors_command_test.cpp
  LIBS tandem_firmware PNG::PNG)

# The button backends through their interface (standard input and evdev on pipes, GPIO's
# refusal without a chip); label unit, as they need no hardware.
tandem_test(test_input unit
  SOURCES input_test.cpp
  LIBS tandem::input tandem_alloc_counter)
