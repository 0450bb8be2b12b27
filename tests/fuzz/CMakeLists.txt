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
  LIBS tandem::core tandem_data_codecs tandem_test_support)

# The stored calibration, with its own mutation test in the file.
tandem_test(test_fuzz_calibration_file fuzz
  SOURCES fuzz_calibration_file.cpp
  LIBS tandem::core tandem_data_codecs)

# Targets whose seeds are their committed corpus (tests/fuzz/corpus/<name>/), mutated
# deterministically under CTest by corpus_mutation_driver.cpp.
function(tandem_corpus_fuzz name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  tandem_test(test_fuzz_${name} fuzz
    SOURCES fuzz_${name}.cpp corpus_mutation_driver.cpp
    LIBS ${F_LIBS})
  target_compile_definitions(test_fuzz_${name} PRIVATE
    TANDEM_FUZZ_CORPUS="${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
endfunction()

tandem_corpus_fuzz(session_row LIBS tandem_data_codecs)
tandem_corpus_fuzz(bundle_manifest LIBS tandem_data_codecs)

# The configuration decoder, compiled into its target with what it needs (not all of the firmware).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZ_TOMLPLUSPLUS REQUIRED IMPORTED_TARGET tomlplusplus)
add_library(tandem_fuzz_config_decoder STATIC ${PROJECT_SOURCE_DIR}/firmware/src/config/config.cpp)
target_include_directories(tandem_fuzz_config_decoder PUBLIC ${PROJECT_SOURCE_DIR}/firmware/src)
target_link_libraries(tandem_fuzz_config_decoder PUBLIC tandem::core tandem::virtual
  PkgConfig::FUZZ_TOMLPLUSPLUS)
tandem_corpus_fuzz(config LIBS tandem_fuzz_config_decoder)

# libFuzzer executables fuzz_<name> for every decoder (the `fuzz` preset: clang-19, whose
# -fsanitize=fuzzer links libFuzzer; the whole build carries -fsanitize=fuzzer-no-link so that the
# decoders' coverage guides it). tests/fuzz/run-libfuzzer.sh runs each for a bounded time.
option(TANDEM_LIBFUZZER "Build the libFuzzer executables (needs clang)" OFF)
if(TANDEM_LIBFUZZER)
  foreach(entry skeleton_text=tandem_core routine_file=tandem_data_codecs session_row=tandem_data_codecs
                bundle_manifest=tandem_data_codecs config=tandem_fuzz_config_decoder)
    string(REPLACE "=" ";" parts ${entry})
    list(GET parts 0 name)
    list(GET parts 1 lib)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
