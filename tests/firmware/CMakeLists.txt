add_library(tandem_run_command STATIC run_command.cpp)
target_compile_definitions(tandem_run_command PRIVATE
  TANDEM_BINARY="${TANDEM_TARGET_LAUNCHER}$<TARGET_FILE:tandem>")
target_include_directories(tandem_run_command PUBLIC ${PROJECT_SOURCE_DIR}/tests/support)
tandem_warnings(tandem_run_command)
add_dependencies(tandem_run_command tandem)

tandem_test(test_commands firmware
  SOURCES score_command_test.cpp
  LIBS tandem_run_command tandem_test_support)

tandem_test(test_real_data data
  SOURCES real_data_test.cpp real_view_angle_test.cpp live_count_data_test.cpp
  LIBS tandem_firmware
  ENVIRONMENT "TANDEM_SHARED_DATA=${TANDEM_SHARED_DATA}")
target_include_directories(test_real_data PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# The frame loop and the kiosk: state machine, loop, end to end on virtual sensors.
tandem_test(test_kiosk firmware
  SOURCES kiosk_machine_test.cpp frame_loop_test.cpp frame_loop_view_test.cpp
          calibration_identity_test.cpp
  LIBS tandem_firmware tandem_alloc_counter)
target_include_directories(test_kiosk PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# The whole kiosk from idle to result, correct against mistaken, on skeletons and through body
# tracking, and five visits of one profile (trend, export): thousands of frames each.
tandem_test(test_kiosk_end_to_end firmware-endtoend
  SOURCES kiosk_end_to_end_test.cpp kiosk_trend_test.cpp kiosk_reps_test.cpp
  LIBS tandem_firmware tandem_alloc_counter)
target_include_directories(test_kiosk_end_to_end PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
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

# Profiles picked on the idle screen and the technician mode: the state machine and through the
# loop.
tandem_test(test_kiosk_profiles firmware
  SOURCES kiosk_profiles_test.cpp kiosk_profiles_loop_test.cpp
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
  LIBS tandem_firmware tandem_test_support tandem_alloc_counter)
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

# The frame loop on the KMS flip path over the fake kernel (tests/display/fake_drm.hpp): a display
# whose flips stop completing stops the watchdog and gets no modeset on the loop's thread; a
# screen unplugged and plugged in again gets its mode set again on the render thread.
pkg_check_modules(TANDEM_FIRMWARE_TEST_DRM REQUIRED IMPORTED_TARGET libdrm)
tandem_test(test_kiosk_screen firmware
  SOURCES wedged_screen_test.cpp screen_replug_test.cpp
  LIBS tandem_firmware PkgConfig::TANDEM_FIRMWARE_TEST_DRM)
target_include_directories(test_kiosk_screen PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src
  ${PROJECT_SOURCE_DIR}/display/src ${PROJECT_SOURCE_DIR}/tests/display)

# The loop's workers and their handoffs (calibration, grading); label workers, which the tsan
# test preset runs under ThreadSanitizer with the usb tier.
tandem_test(test_loop_workers workers
  SOURCES loop_workers_test.cpp repetition_tally_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_loop_workers PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# The screen drawn on a render thread: the hand-over and its answer (workers: under TSan too).
tandem_test(test_threaded_screen workers
  SOURCES threaded_screen_test.cpp
  LIBS tandem_firmware tandem_alloc_counter)
target_include_directories(test_threaded_screen PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# The offline runs (simulated clock) are reproducible: the loop's time stands while its workers
# work, and two runs of one performance through the body tracker grade alike (no Mesa).
tandem_test(test_offline_runs firmware
  SOURCES offline_runs_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_offline_runs PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# The stick's script mounts only vfat and exfat.
add_test(NAME stick_mounts_only_fat
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_stick_mount.sh ${PROJECT_SOURCE_DIR}/systemd/tandem-stick)
set_tests_properties(stick_mounts_only_fat PROPERTIES LABELS firmware)

# A sensor that comes back has its body tracker reset; one that comes back moved voids the
# calibration.
tandem_test(test_sensor_return firmware
  SOURCES sensor_return_test.cpp sensor_moved_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_sensor_return PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# Spoken cues: synthesis, the WAV track, the cue queue's rules, ALSA's null device, no sound
# device (the kiosk goes on), the mute, and through the loop (no allocation with speech on).
tandem_test(test_speech firmware
  SOURCES speech_test.cpp speech_loop_test.cpp kiosk_mute_test.cpp
  LIBS tandem_firmware tandem_run_command tandem_alloc_counter)
target_include_directories(test_speech PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# The loop with its voice on and the sound held: no allocation, the same frames shown as with
# the voice off, the synthesis and the sound off the loop's thread.
tandem_test(test_speech_off_loop firmware
  SOURCES speech_off_loop_test.cpp
  LIBS tandem_firmware tandem_run_command tandem_alloc_counter)
target_include_directories(test_speech_off_loop PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
# `tandem demo --audio-out`: whole sessions, mistaken and correct (slow; firmware-endtoend).
tandem_test(test_speech_demo firmware-endtoend
  SOURCES speech_demo_test.cpp
  LIBS tandem_firmware tandem_run_command)
target_include_directories(test_speech_demo PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
target_compile_definitions(test_speech PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# tandem eval reps --keep: the kept virtual performances are read back as they were counted.
tandem_test(test_eval_reps_keep firmware
  SOURCES eval_reps_keep_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_eval_reps_keep PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
