# The test suites. One GoogleTest executable per file:
#   tests/<folder>/<name>_test.cpp -> bin/<name>_test
# ctest labels:
#   unit         kernels, readers and writers in-process (ctest -L unit: seconds)
#   integration  the built programs run as a user runs them, the installed package
#   benchmark    each micro-benchmark binary once, briefly, so it cannot rot, and the
#                contact kernels' hot paths checked allocation-free
#   style        clang-format over the tracked sources (when clang-format is found)
find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# Test files that run the built programs or whole scenes.
set(BEAMCONTACT_INTEGRATION_TESTS cli_test bench_test validation_test schema_test paraview_output_test scale_weave_test
    paper_regression_test characterization_test verify_test)

# Oracles and helpers shared by the tests (tests/support/): not part of the program.
file(GLOB TEST_SUPPORT_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/support/*.cpp)
add_library(beamcontact_test_support STATIC ${TEST_SUPPORT_SOURCES})
target_link_libraries(beamcontact_test_support PUBLIC harness GTest::gtest PRIVATE ZLIB::ZLIB beamcontact_flags)

# Test files whose own bodies do heavy arithmetic (dense-sampling and distance oracles
# in loops). Under the sanitizers they are optimized (-O1, as the libraries) and the
# other test files compile with -O0: with the fuzz instrumentation's move to the harness
# (CMakeLists.txt) that took a third off the sanitizer build, and the unoptimized
# oracles had made these files' tests up to 7 times slower.
set(BEAMCONTACT_COMPUTE_HEAVY_TESTS convex_distance_test node_to_surface_test msms_local_problem_test
    msms_global_search_test)

# The settings every test executable shares.
function(beamcontact_test_settings target)
  target_link_libraries(${target} PRIVATE beamcontact_test_support harness GTest::gtest_main GTest::gmock
                        nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus beamcontact_flags)
  target_compile_definitions(${target} PRIVATE
    BEAMCONTACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    BEAMCONTACT_BINARY_DIR="${PROJECT_BINARY_DIR}"
    BEAMCONTACT_TEST_PYTHON="${BEAMCONTACT_PYTHON}"
    BEAMCONTACT_TEST_PYTHON_HAS_JSONSCHEMA=$<BOOL:${BEAMCONTACT_PYTHON_HAS_JSONSCHEMA}>
    BEAMCONTACT_TEST_PYTHON_HAS_MESHIO=$<BOOL:${BEAMCONTACT_PYTHON_HAS_MESHIO}>)
  if(BEAMCONTACT_SANITIZE AND NOT target IN_LIST BEAMCONTACT_COMPUTE_HEAVY_TESTS)
    target_compile_options(${target} PRIVATE -O0)
  endif()
endfunction()

# The third-party headers of the tests, parsed once into a precompiled header instead
# of once per test file: the libraries' common headers (CMakeLists.txt) and the test
# frameworks'. It holds only third-party and standard headers, so a test file must
# still include what it uses from the project. A test file built with other flags
# than the header (a compute-heavy one under the sanitizers) parses its own.
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp
     CONTENT "// Owns the precompiled header that the test executables reuse.\n")
add_library(beamcontact_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp)
beamcontact_test_settings(beamcontact_test_pch)
target_precompile_headers(beamcontact_test_pch PRIVATE ${BEAMCONTACT_COMMON_HEADERS}
  <cstdio> <cstdlib> <filesystem> <fstream> <functional> <map> <memory> <random> <set> <sstream>
  <Eigen/Sparse> <gmock/gmock.h> <gtest/gtest.h> <nlohmann/json.hpp>)

file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*_test.cpp)
foreach(test_source IN LISTS TEST_SOURCES)
  get_filename_component(test_name ${test_source} NAME_WE)
  add_executable(${test_name} ${test_source})
  beamcontact_test_settings(${test_name})
  if(NOT (BEAMCONTACT_SANITIZE AND test_name IN_LIST BEAMCONTACT_COMPUTE_HEAVY_TESTS))
    target_precompile_headers(${test_name} REUSE_FROM beamcontact_test_pch)
  endif()
  if(test_name IN_LIST BEAMCONTACT_INTEGRATION_TESTS)
    set(label integration)
  else()
    set(label unit)
  endif()
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 900 LABELS ${label})
endforeach()
# The scene reader's fuzz target (BEAMCONTACT_FUZZ=ON, clang): run by
# scripts/fuzz_scene_reader.sh; its findings are replayed by scene_reader_regression_test.
if(BEAMCONTACT_FUZZ)
  add_executable(scene_reader_fuzz ${PROJECT_SOURCE_DIR}/tests/fuzz/scene_reader_fuzz.cpp)
  target_link_libraries(scene_reader_fuzz PRIVATE harness beamcontact_flags)
  target_link_options(scene_reader_fuzz PRIVATE -fsanitize=fuzzer)
endif()

# The command-line tests run the program, so it must be built first.
foreach(program_test cli_test bench_test)
  if(TARGET ${program_test})
    add_dependencies(${program_test} beamcontact)
  endif()
endforeach()

# The installed package: install into the build tree, build a small consumer
# against it with find_package(beamcontact), run the consumer and the installed
# program on the installed data.
add_test(NAME package.installed_tree_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE=${PROJECT_SOURCE_DIR}/tests/package/consumer
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/package_test
                 -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${PROJECT_SOURCE_DIR}/tests/package/check_installed_package.cmake)
set_tests_properties(package.installed_tree_consumer PROPERTIES LABELS integration TIMEOUT 900)
# add_subdirectory(): the project configures as a sub-project of another one.
add_test(NAME package.add_subdirectory_configures
         COMMAND ${CMAKE_COMMAND}
                 -DPROJECT_SOURCE=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/subproject_test
                 -P ${PROJECT_SOURCE_DIR}/tests/package/check_add_subdirectory.cmake)
set_tests_properties(package.add_subdirectory_configures PROPERTIES LABELS integration TIMEOUT 300)

if(TARGET micro_benchmarks)
  add_test(NAME benchmark.micro_benchmarks_run
           COMMAND micro_benchmarks --benchmark_min_time=0.001)
  set_tests_properties(benchmark.micro_benchmarks_run PROPERTIES LABELS benchmark TIMEOUT 600)
  # The contact kernels' timed loops allocate nothing (benchmarks/micro/summarize.py --check).
  # Not under a sanitizer, which owns malloc (the counter is off there).
  if(BEAMCONTACT_PYTHON AND NOT BEAMCONTACT_SANITIZE)
    add_test(NAME benchmark.contact_kernels_allocation_free
             COMMAND ${BEAMCONTACT_PYTHON} ${PROJECT_SOURCE_DIR}/benchmarks/micro/summarize.py
                     --check $<TARGET_FILE:micro_benchmarks>)
    set_tests_properties(benchmark.contact_kernels_allocation_free
                         PROPERTIES LABELS benchmark TIMEOUT 300)
  endif()
endif()

find_program(BEAMCONTACT_CLANG_FORMAT NAMES clang-format clang-format-14)
if(BEAMCONTACT_CLANG_FORMAT AND EXISTS ${PROJECT_SOURCE_DIR}/.git)
  add_test(NAME style.clang_format
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DCLANG_FORMAT=${BEAMCONTACT_CLANG_FORMAT}
                   -P ${PROJECT_SOURCE_DIR}/tests/style/check_format.cmake)
  set_tests_properties(style.clang_format PROPERTIES LABELS style TIMEOUT 300)
endif()
