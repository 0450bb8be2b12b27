# Fuzz targets for every decoder (SPEC §12). Each fuzz_<name>.cpp defines the libFuzzer entry
# point; the mutation driver runs it under CTest (label fuzz) with the project's compiler. (A
# libFuzzer build needs clang with C++23 std::expected, which Debian 12's clang 14 lacks.)
function(tandem_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  tandem_test(test_fuzz_${name} fuzz
    SOURCES fuzz_${name}.cpp mutation_driver.cpp
    LIBS ${F_LIBS} tandem_test_support)
endfunction()

tandem_fuzz(skeleton_text LIBS tandem::core)

# The routine file: its own driver (binary frames behind a checksum; see routine_mutation_driver).
tandem_test(test_fuzz_routine_file fuzz
  SOURCES fuzz_routine_file.cpp routine_mutation_driver.cpp
  LIBS tandem::core tandem_test_support)

# The stored calibration and the configuration, each with its own mutation test in the file.
tandem_test(test_fuzz_calibration_file fuzz
  SOURCES fuzz_calibration_file.cpp
  LIBS tandem::core)
tandem_test(test_fuzz_config fuzz
  SOURCES fuzz_config.cpp
  LIBS tandem_firmware)
target_include_directories(test_fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/firmware/src)
