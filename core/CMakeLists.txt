# core: the domain, pure C++ and Eigen. No I/O, no threads, no other library (DESIGN.md).
add_library(tandem_core
  src/body_frame.cpp
  src/buttons.cpp
  src/calibration.cpp
  src/calibration_file.cpp
  src/coaching/coach.cpp
  src/coaching/cue_rules.cpp
  src/coaching/routine_motion.cpp
  src/coaching/session_score.cpp
  src/colour_map.cpp
  src/feature_noise.cpp
  src/features.cpp
  src/grading.cpp
  src/idtw.cpp
  src/idtw_shared.cpp
  src/joints.cpp
  src/limb_scores.cpp
  src/own_repetitions.cpp
  src/range_of_motion.cpp
  src/repetitions.cpp
  src/result.cpp
  src/routine.cpp
  src/routine_file.cpp
  src/skeleton.cpp
  src/skeleton_text.cpp
  src/trend.cpp
  src/voting.cpp
  src/tracking/body_model.cpp
  src/tracking/body_tracker.cpp
  src/tracking/geodesic_extrema.cpp
  src/tracking/limb_lengths.cpp
  src/tracking/limb_search.cpp
  src/tracking/forward_reach.cpp
  src/tracking/arm_along_ray.cpp
  src/tracking/hand_finder.cpp
  src/tracking/front_hand.cpp
  src/tracking/hand_track.cpp
  src/tracking/model_fit.cpp
  src/tracking/sdk_joints.cpp
  src/tracking/sdk_elbows.cpp
  src/tracking/bent_legs.cpp
  src/tracking/folded_leg.cpp
  src/tracking/joint_smoother.cpp
  src/tracking/segmentation.cpp
  src/tracking/visibility.cpp
)
add_library(tandem::core ALIAS tandem_core)
target_include_directories(tandem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(tandem_core PUBLIC Eigen3::Eigen)
tandem_warnings(tandem_core)
# The hot kernels (IDTW's column update) vectorise only when sqrt need not set errno; core never
# reads errno from maths.
target_compile_options(tandem_core PRIVATE -fno-math-errno)
# IDTW's column updates are compiled for several instruction sets (idtw.cpp, idtw_shared.cpp);
# without contraction into fused multiply-adds every variant, and the arm64 build, computes the
# same costs bit for bit.
set_source_files_properties(src/idtw.cpp src/idtw_shared.cpp PROPERTIES COMPILE_OPTIONS
  -ffp-contract=off)
