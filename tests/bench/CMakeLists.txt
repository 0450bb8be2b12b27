# Google Benchmark, one per per-frame stage; each states its budget (SPEC §11). Run them from a
# release build:  cmake --workflow --preset bench && build/release/tests/bench/bench_pipeline
# (the `benchmarks` target builds them all).
find_package(benchmark REQUIRED)
add_custom_target(benchmarks)

function(tandem_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
  tandem_warnings(${name})
  add_dependencies(benchmarks ${name})
endfunction()

# Voting, IDTW and limb scores, alone and as one frame (core/include/core/idtw.hpp).
tandem_bench(bench_pipeline SOURCES pipeline_bench.cpp LIBS tandem_test_support)
# The person's own repetitions at a session's end (core/include/core/own_repetitions.hpp).
tandem_bench(bench_repetitions SOURCES repetitions_bench.cpp LIBS tandem::core)
# The session screen's frame on Mesa's llvmpipe at 1280x720 (display/include/display/renderer.hpp).
tandem_bench(bench_display SOURCES display_bench.cpp LIBS tandem::display)
# The loop's side of a frame drawn on the render thread (firmware/src/loop/threaded_screen.hpp).
tandem_bench(bench_display_handover SOURCES display_handover_bench.cpp LIBS tandem_firmware)
target_include_directories(bench_display_handover PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src
  ${PROJECT_SOURCE_DIR}/tests/firmware ${PROJECT_SOURCE_DIR}/tests/support)
# Kinect depth path: assembly + unpacking + raw-to-mm per frame (drivers/kinect/include/kinect/protocol.hpp).
tandem_bench(bench_kinect SOURCES kinect_bench.cpp LIBS tandem::kinect)
target_include_directories(bench_kinect PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../drivers)

# The virtual Kinect: one 640x480 depth frame (body, floor, wall, projector shadow, disparity
# quantisation, noise, edge holes). Budget: a few milliseconds on one core (issue 3).
tandem_bench(bench_virtual_render SOURCES virtual_render_bench.cpp LIBS tandem::virtual)

# Body tracking of one 640x480 frame (core/include/core/tracking/body_tracker.hpp). Budget: under
# 5 ms per sensor frame on one core (SPEC §11), median and p99.
tandem_bench(bench_tracking SOURCES tracking_bench.cpp LIBS tandem::virtual)

# The loop's side of the spoken cues (firmware/src/loop/speech_stage.hpp). Budget: well under
# 1 us per frame.
tandem_bench(bench_speech SOURCES speech_bench.cpp LIBS tandem_firmware)
target_include_directories(bench_speech PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
