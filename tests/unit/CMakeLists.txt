add_library(tandem_test_support STATIC ${CMAKE_CURRENT_SOURCE_DIR}/../support/synthetic_person.cpp)
target_include_directories(tandem_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../support)
target_link_libraries(tandem_test_support PUBLIC tandem::core)
tandem_warnings(tandem_test_support)

tandem_test(test_core unit
  SOURCES joints_test.cpp colour_map_test.cpp alloc_counter_test.cpp skeleton_text_test.cpp
          idtw_test.cpp grading_test.cpp trend_test.cpp calibration_test.cpp voting_test.cpp
          alloc_free_loop_test.cpp statistics_test.cpp
  LIBS tandem_test_support tandem_alloc_counter)

# The IDTW tests compare the kernels with a cell-by-cell reference exactly: the reference is
# computed without fused multiply-adds too (as core's IDTW sources are), or on arm64, where the
# compiler contracts by default, the two round differently.
set_source_files_properties(idtw_test.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# IDTW's column kernels against each other (an internal header of core).
tandem_test(test_idtw_kernels unit
  SOURCES idtw_kernels_test.cpp
  LIBS tandem::core)
target_include_directories(test_idtw_kernels PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
set_source_files_properties(idtw_kernels_test.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# The strict-tier helper (tests/support/tier_skip.hpp).
tandem_test(test_tier_skip unit
  SOURCES tier_skip_test.cpp
  LIBS tandem_tier_skip)

tandem_test(test_routine unit
  SOURCES routine_file_test.cpp
  LIBS tandem_test_support tandem_data_codecs)
target_compile_definitions(test_routine PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

tandem_test(test_buttons unit
  SOURCES buttons_test.cpp
  LIBS tandem::core)

tandem_test(test_calibration_file unit
  SOURCES calibration_file_test.cpp
  LIBS tandem::core tandem_data_codecs)

# Body tracking (core/tracking) on the virtual Kinect.
tandem_test(test_tracking unit
  SOURCES tracking_segmentation_test.cpp tracking_tracker_test.cpp tracking_visibility_test.cpp
          tracking_smoother_test.cpp tracking_sdk_joints_test.cpp tracking_arm_recovery_test.cpp
          tracking_neck_test.cpp tracking_sdk_elbows_test.cpp tracking_hand_finder_test.cpp
          tracking_torso_volume_test.cpp tracking_raised_knee_test.cpp tracking_front_hand_test.cpp
          tracking_hand_track_test.cpp tracking_bent_legs_test.cpp tracking_folded_leg_test.cpp
          tracking_seated_test.cpp
  LIBS tandem::virtual tandem_alloc_counter)

# The grading evaluation's arithmetic (AUC, Spearman), the real sets' layout and the movement
# quality (SPARC, LDLJ, speed peaks), on made-up data.
tandem_test(test_grading_eval_stats unit
  SOURCES grading_eval_stats_test.cpp grading_eval_quality_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_grading_eval_stats PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# Coaching in words and the score (core/coaching), and the routine file's author cues.
tandem_test(test_coaching unit
  SOURCES coaching_test.cpp
  LIBS tandem_test_support tandem_alloc_counter tandem_data_codecs)

# The arrows of doc/DESIGN.md read from every #include of the tree.
tandem_test(test_include_arrows unit
  SOURCES include_arrows_test.cpp)
target_compile_definitions(test_include_arrows PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
