add_library(tandem_run_command STATIC run_command.cpp)
target_compile_definitions(tandem_run_command PRIVATE
  TANDEM_BINARY="${TANDEM_TARGET_LAUNCHER}$<TARGET_FILE:tandem>")
tandem_warnings(tandem_run_command)
add_dependencies(tandem_run_command tandem)

tandem_test(test_commands firmware
  SOURCES score_command_test.cpp
  LIBS tandem_run_command tandem_test_support)

tandem_test(test_real_data data
  SOURCES real_data_test.cpp
  LIBS tandem_firmware
  ENVIRONMENT "TANDEM_SHARED_DATA=${TANDEM_SHARED_DATA}")
target_include_directories(test_real_data PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# The frame loop and the kiosk: state machine, loop, end to end on virtual sensors.
tandem_test(test_kiosk firmware
  SOURCES kiosk_machine_test.cpp frame_loop_test.cpp kiosk_end_to_end_test.cpp
  LIBS tandem_firmware tandem_alloc_counter)
target_include_directories(test_kiosk PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# Configuration, routine library and their commands.
tandem_test(test_platform firmware
  SOURCES config_test.cpp routine_library_test.cpp routines_command_test.cpp
          calibration_store_test.cpp
  LIBS tandem_firmware tandem_run_command tandem_test_support)
target_include_directories(test_platform PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
target_compile_definitions(test_platform PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The service wrappers: watchdog on a stand-in notification socket, the log queue.
tandem_test(test_service firmware
  SOURCES service_test.cpp
  LIBS tandem_firmware tandem_run_command tandem_alloc_counter)
target_include_directories(test_service PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# The systemd unit: systemd-analyze verify and its security rating (2.0 or less: systemd's
# "OK" band or better; skipped where systemd-analyze is absent).
add_test(NAME systemd_unit_checks
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_systemd_unit.sh
          ${PROJECT_SOURCE_DIR}/systemd/tandem.service $<TARGET_FILE:tandem> 20)
set_tests_properties(systemd_unit_checks PROPERTIES LABELS firmware SKIP_RETURN_CODE 77)

# tandem track on depth frames from tandem simulate (body tracking through the command).
tandem_test(test_track_command firmware
  SOURCES track_command_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_track_command PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# Profiles picked on the idle screen and the technician mode: the state machine, through the
# loop, and the whole kiosk training one profile five times (trend, export).
tandem_test(test_kiosk_profiles firmware
  SOURCES kiosk_profiles_test.cpp kiosk_profiles_loop_test.cpp kiosk_trend_test.cpp
  LIBS tandem_firmware tandem_alloc_counter)
target_include_directories(test_kiosk_profiles PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# tandem record --source virtual (an expert recorded without a Kinect).
tandem_test(test_record_command firmware
  SOURCES record_command_test.cpp
  LIBS tandem_firmware tandem_run_command)
target_include_directories(test_record_command PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# The command line: --help on every command, --flag=value, --, unknown options (exit 2).
tandem_test(test_command_line firmware
  SOURCES command_line_test.cpp
  LIBS tandem_firmware tandem_run_command)
# The loop's grading stage: the session's noise floor from the countdown's frames.
tandem_test(test_grading_stage firmware
  SOURCES grading_stage_test.cpp
  LIBS tandem_firmware tandem_test_support)
target_include_directories(test_grading_stage PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# tandem eval tracking on depth as other recordings bring it (half resolution, no background).
tandem_test(test_eval_tracking_command firmware
  SOURCES eval_tracking_command_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_eval_tracking_command PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# Body tracking on real depth against the Kinect SDK's skeleton (UTD-MHAD, from TANDEM_SHARED_DATA).
tandem_test(test_real_tracking data
  SOURCES real_tracking_test.cpp
  LIBS tandem_firmware
  ENVIRONMENT "TANDEM_SHARED_DATA=${TANDEM_SHARED_DATA}")
target_include_directories(test_real_tracking PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
