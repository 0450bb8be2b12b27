# firmware: everything of the `tandem` binary except main() lives in tandem_firmware, so that
# firmware tests link the same code the binary runs.
configure_file(include/firmware/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/firmware/version.hpp)

add_library(tandem_firmware
  src/cli/args.cpp
  src/cli/commands.cpp
  src/cli/cmd_score.cpp
  src/cli/cmd_trend.cpp
  src/cli/cmd_screens.cpp
  src/cli/cmd_version.cpp
  src/cli/recording_input.cpp
  src/io/text_file.cpp
  src/cli/cmd_sensors.cpp
  src/cli/cmd_simulate.cpp
  src/io/png_file.cpp
)
target_include_directories(tandem_firmware PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_firmware PUBLIC tandem::core tandem::display)
target_link_libraries(tandem_firmware PUBLIC tandem::virtual)
tandem_warnings(tandem_firmware)
find_package(PNG REQUIRED)
target_link_libraries(tandem_firmware PUBLIC tandem::kinect_usb PRIVATE PNG::PNG)

add_executable(tandem src/main.cpp)
target_include_directories(tandem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem PRIVATE tandem_firmware)
tandem_warnings(tandem)
install(TARGETS tandem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The frame loop, its sources and the kiosk state machine (SPEC §1, §10).
target_sources(tandem_firmware PRIVATE
  src/loop/clock.cpp
  src/loop/virtual_source.cpp
  src/loop/replay_source.cpp
  src/loop/kinect_source.cpp
  src/loop/tracking_stage.cpp
  src/loop/pairing.cpp
  src/loop/grading_stage.cpp
  src/loop/calibration_worker.cpp
  src/loop/frame_loop.cpp
  src/loop/frame_loop_screens.cpp
  src/loop/virtual_routine.cpp
  src/kiosk/kiosk_machine.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(tandem_firmware PUBLIC Threads::Threads)
target_sources(tandem_firmware PRIVATE
  src/demo/demo_scene.cpp
  src/demo/png_tap.cpp
  src/demo/demo_run.cpp
  src/cli/cmd_demo.cpp
)
# Configuration, routine library and the box's files (toml++ through pkg-config, so that the
# cross build finds the sysroot's).
pkg_check_modules(TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
target_sources(tandem_firmware PRIVATE
  src/config/config.cpp
  src/cli/state_options.cpp
  src/cli/cmd_config.cpp
  src/cli/cmd_routines.cpp
  src/io/binary_file.cpp
  src/routines/library.cpp
  src/routines/shipped_routines.cpp
)
target_link_libraries(tandem_firmware PRIVATE PkgConfig::TOMLPLUSPLUS)
# The six shipped routines (made by `tandem routines make --out firmware/routines`).
install(DIRECTORY routines/ DESTINATION ${CMAKE_INSTALL_DATADIR}/tandem/routines
        FILES_MATCHING PATTERN "*.routine")

# The service: sd_notify watchdog and the loop's log queue to the journal (libsystemd).
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(Threads REQUIRED)
target_sources(tandem_firmware PRIVATE
  src/service/watchdog.cpp
  src/service/log_queue.cpp
)
target_link_libraries(tandem_firmware PRIVATE PkgConfig::LIBSYSTEMD Threads::Threads)
target_sources(tandem_firmware PRIVATE
  src/loop/realtime.cpp
  src/cli/cmd_kiosk.cpp
)
target_link_libraries(tandem_firmware PUBLIC tandem::input)
# Routines shipped in this tree, for runs from a build folder (the package installs them to
# /usr/share/tandem/routines, which is looked at first).
target_compile_definitions(tandem_firmware PRIVATE
  TANDEM_SOURCE_ROUTINES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/routines")


# The calibration kept in the state folder.
target_sources(tandem_firmware PRIVATE src/calibration/calibration_store.cpp)

# The buttons' backends (drivers/input) for the frame loop.
target_link_libraries(tandem_firmware PUBLIC tandem::input)
