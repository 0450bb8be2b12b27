# The virtual Kinect (SPEC §3.2): rendering, motion, skeleton-level mode; the command; BVH data.
tandem_test(test_virtual unit
  SOURCES render_test.cpp visibility_test.cpp motion_test.cpp sdk_skeleton_test.cpp bvh_test.cpp
  LIBS tandem::virtual tandem_alloc_counter)

# Every exercise, correct and mistaken, by several simulated people: slow (tens of seconds).
tandem_test(test_virtual_grading simulation
  SOURCES grading_e2e_test.cpp
  LIBS tandem::virtual)

tandem_test(test_virtual_data data
  SOURCES bvh_data_test.cpp
  LIBS tandem::virtual
  ENVIRONMENT "TANDEM_SHARED_DATA=${TANDEM_SHARED_DATA}")

tandem_test(test_simulate_command firmware
  SOURCES simulate_command_test.cpp
  LIBS tandem_firmware)
target_include_directories(test_simulate_command PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)

# Repetitions and range of motion on the virtual person's true joints.
tandem_test(test_repetitions unit
  SOURCES repetitions_test.cpp
  LIBS tandem::virtual tandem_alloc_counter)
