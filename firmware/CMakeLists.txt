# firmware: everything of the `tandem` binary except main() lives in tandem_firmware, so that
# firmware tests link the same code the binary runs.
configure_file(include/firmware/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/firmware/version.hpp)

add_library(tandem_firmware
  src/cli/commands.cpp
  src/cli/cmd_score.cpp
  src/cli/score_report.cpp
  src/cli/cmd_trend.cpp
  src/cli/cmd_screens.cpp
  src/cli/cmd_version.cpp
  src/io/recording_input.cpp
  src/io/text_file.cpp
  src/cli/cmd_sensors.cpp
  src/cli/sensor_survey.cpp
  src/cli/cmd_simulate.cpp
  src/simulate/simulation_files.cpp
  src/cli/cmd_eval.cpp
  src/cli/cmd_eval_grading.cpp
  src/eval/grading_eval.cpp
  src/eval/grading_groups.cpp
  src/eval/virtual_people.cpp
  src/cli/grading_report.cpp
  src/eval/grading_plot.cpp
  src/cli/cmd_eval_reps.cpp
  src/cli/reps_report.cpp
  src/eval/reps_eval.cpp
  src/eval/rank_stats.cpp
  src/eval/real_sets.cpp
  src/eval/movement_quality.cpp
  src/eval/real_grading.cpp

  src/io/png_read.cpp
  src/io/depth_frames.cpp
  src/cli/cmd_track.cpp
  src/cli/cmd_eval_tracking.cpp
  src/cli/tracking_plot.cpp
  src/eval/tracking_real.cpp
  src/eval/virtual_tracking.cpp
  src/cli/tracking_report.cpp
)
target_include_directories(tandem_firmware PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_firmware PUBLIC tandem::core tandem::display)
target_link_libraries(tandem_firmware PUBLIC tandem::virtual)
tandem_warnings(tandem_firmware)
target_link_libraries(tandem_firmware PUBLIC tandem::kinect_usb)

add_executable(tandem src/main.cpp)
target_include_directories(tandem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem PRIVATE tandem_firmware)
tandem_warnings(tandem)
install(TARGETS tandem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The frame loop, its sources and the kiosk state machine (SPEC §1, §10).
target_sources(tandem_firmware PRIVATE
  src/loop/clock.cpp
  src/loop/tracking_stage.cpp
  src/loop/pairing.cpp
  src/loop/grading_stage.cpp
  src/loop/cue_stage.cpp
  src/loop/repetition_stage.cpp
  src/loop/repetition_tally.cpp
  src/loop/grading_worker.cpp
  src/loop/calibration_worker.cpp
  src/loop/recording_saver.cpp
  src/loop/sensor_intake.cpp
  src/loop/calibration_stage.cpp
  src/loop/voting_stage.cpp
  src/loop/export_notice_stage.cpp
  src/loop/recording_stage.cpp
  src/loop/session_grading_stage.cpp
  src/loop/session_keeper.cpp
  src/loop/kiosk_screens.cpp
  src/loop/screens/calibration_screen.cpp
  src/loop/screens/countdown_screen.cpp
  src/loop/screens/idle_screen.cpp
  src/loop/screens/message_screen.cpp
  src/loop/screens/result_screen.cpp
  src/loop/screens/session_screen.cpp
  src/loop/screens/technician_screen.cpp
  src/loop/frame_loop.cpp
  src/loop/threaded_screen.cpp
  src/loop/virtual_routine.cpp
  src/kiosk/kiosk_machine.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(tandem_firmware PUBLIC Threads::Threads)
target_sources(tandem_firmware PRIVATE
  src/demo/demo_run.cpp
  src/demo/tracker_floor.cpp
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
  src/cli/routine_report.cpp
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
# The sources (virtual Kinects and their room, replays, Kinects), the configuration's sensors
# opened from them, and the one assembly of the kiosk (kiosk, demo,
# screens).
target_sources(tandem_firmware PRIVATE
  src/sources/virtual_source.cpp
  src/sources/virtual_scene.cpp
  src/sources/replay_source.cpp
  src/sources/kinect_source.cpp
  src/sources/sensor_set.cpp
  src/app/png_tap.cpp
  src/app/kiosk_display.cpp
  src/app/kiosk_buttons.cpp
  src/app/kiosk_assembly.cpp
  src/app/kiosk_service.cpp
  src/app/sample_screens.cpp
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

# The data side (SPEC §8, §9, §12): session database, profiles, progress, report export, signed
# routine bundles and their import. Its own library so that its tests link only what they use.
find_package(SQLite3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# The decoders of what the box reads back or from a stick (session rows, bundle manifests, key
# files): a small library of their own, which the fuzz targets link.
add_library(tandem_data_codecs
  src/io/atomic_file.cpp
  src/store/session_row.cpp
  src/bundle/manifest.cpp
  src/bundle/keys.cpp
  src/io/sha256.cpp
)
target_include_directories(tandem_data_codecs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_data_codecs PUBLIC tandem::core PRIVATE PkgConfig::SODIUM)
tandem_warnings(tandem_data_codecs)
add_library(tandem_store
  src/store/session_db.cpp
  src/store/session_writer.cpp
  src/store/profile_roster.cpp
  src/store/roster_watch.cpp
  src/store/progress.cpp
  src/store/progress_screen.cpp
  src/store/csv_text.cpp
  src/store/report_export.cpp
  src/store/report_seal.cpp
  src/store/profile_report.cpp
  src/store/report_chart.cpp
  src/store/profile_report_export.cpp
  src/store/export_status.cpp
  src/store/export_watch.cpp
  src/bundle/bundle_import.cpp
  src/bundle/bundle_sign.cpp
  src/bundle/routine_check.cpp
  src/record/routine_recorder.cpp
  src/record/take_to_routine.cpp
)
target_include_directories(tandem_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_store PUBLIC tandem_data_codecs tandem::core tandem::display
  PRIVATE SQLite::SQLite3 PkgConfig::SODIUM)
tandem_warnings(tandem_store)
target_link_libraries(tandem_firmware PUBLIC tandem_store)
target_sources(tandem_firmware PRIVATE
  src/cli/data_options.cpp
  src/cli/cmd_users.cpp
  src/cli/cmd_export.cpp
  src/cli/cmd_report.cpp
  src/cli/routine_book.cpp
  src/cli/cmd_unseal.cpp
  src/cli/cmd_keygen.cpp
  src/cli/cmd_sign.cpp
  src/cli/cmd_import.cpp
  src/cli/cmd_record.cpp
)

# The command line: CLI11 (header-only, read by src/cli/command_line.cpp alone) through its CMake
# package; where a sysroot holds the header without the package file, through the header.
find_package(CLI11 2.1 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  find_path(TANDEM_CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${TANDEM_CLI11_INCLUDE_DIR})
endif()
target_sources(tandem_firmware PRIVATE
  src/cli/command_line.cpp
  src/cli/dispatch.cpp
  src/cli/number.cpp
)
target_link_libraries(tandem_firmware PRIVATE CLI11::CLI11)

# Spoken cues (SPEC §7.2): espeak-ng synthesises on the speech thread, ALSA plays, or a WAV track
# takes the session's cues (`tandem demo --audio-out`); the loop's stage only queues them.
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
target_sources(tandem_firmware PRIVATE
  src/speech/cue_scheduler.cpp
  src/speech/speech_engine.cpp
  src/speech/wav_file.cpp
  src/speech/speech_track.cpp
  src/speech/alsa_output.cpp
  src/speech/speaker.cpp
  src/speech/speech_setup.cpp
  src/loop/speech_stage.cpp
)
target_link_libraries(tandem_firmware PRIVATE PkgConfig::ESPEAK_NG PkgConfig::ALSA)
