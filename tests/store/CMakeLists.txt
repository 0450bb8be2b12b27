# Tier "store": the session database, profiles, progress, report export, signed routine bundles
# and their import, and power cuts during writes (SPEC §8, §9, §12).
find_package(SQLite3 REQUIRED)
add_library(tandem_store_fixtures STATIC store_fixtures.cpp)
target_include_directories(tandem_store_fixtures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tandem_store_fixtures PUBLIC tandem_store tandem_test_support GTest::gtest
                      PRIVATE SQLite::SQLite3)
tandem_warnings(tandem_store_fixtures)

tandem_test(test_store store
  SOURCES session_db_test.cpp session_writer_test.cpp progress_test.cpp export_test.cpp
    kiosk_data_test.cpp routine_recorder_test.cpp session_reps_test.cpp session_score_test.cpp
    csv_text_test.cpp
  LIBS tandem_store_fixtures tandem_alloc_counter SQLite::SQLite3)
tandem_test(test_bundle_import store
  SOURCES bundle_import_test.cpp
  LIBS tandem_store_fixtures)
# Its own tier: a thousand SIGKILLs per case, run natively (skipped under qemu-user, see the
# aarch64 preset).
tandem_test(test_power_cut powercut
  SOURCES power_cut_test.cpp
  LIBS tandem_store_fixtures)
tandem_test(test_data_commands store
  SOURCES data_commands_test.cpp
  LIBS tandem_store_fixtures tandem_run_command)
target_include_directories(test_data_commands PRIVATE ${PROJECT_SOURCE_DIR}/tests/firmware)
# The idle screen's roster, reloaded off the loop, and the last pick kept.
tandem_test(test_roster_watch store
  SOURCES roster_watch_test.cpp
  LIBS tandem_store_fixtures)
# What a stick's export did: left by `tandem export`, read off the loop, said on the kiosk's screen.
tandem_test(test_export_notice store
  SOURCES export_notice_test.cpp
  LIBS tandem_store_fixtures tandem_run_command tandem_firmware)
target_include_directories(test_export_notice PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src
  ${PROJECT_SOURCE_DIR}/tests/firmware)
# New folders synced in their parent (its own binary: it replaces fsync to see what is synced).
tandem_test(test_folder_sync store
  SOURCES folder_sync_test.cpp
  LIBS tandem_store_fixtures)
target_include_directories(test_folder_sync PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
