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
  src/io/png_read.cpp
  src/cli/cmd_track.cpp
  src/cli/cmd_eval_tracking.cpp
  src/cli/tracking_plot.cpp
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
