cmake_minimum_required(VERSION 3.25)
project(beamcontact VERSION 0.1.0 LANGUAGES CXX)

# Research benchmark harness for beam-to-beam contact formulations.
# Dependencies run one way: benchmarks -> formulations -> beams.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(BEAMCONTACT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(BEAMCONTACT_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(ccd REQUIRED CONFIG)
find_package(fcl 0.7 REQUIRED CONFIG)
find_package(NLopt 2.7 REQUIRED CONFIG
             HINTS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx")
find_package(tomlplusplus REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)

find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
  IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "${SUITESPARSECONFIG_LIBRARY}")

# Warnings as errors for the project's own code only (third-party headers come
# in as SYSTEM includes through their imported targets).
add_library(beamcontact_warnings INTERFACE)
target_compile_options(beamcontact_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Werror)

# One library per top-level folder; sources are globbed so adding a file needs
# no CMake change.
file(GLOB BEAMS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/beams/*.cpp)
add_library(beams STATIC ${BEAMS_SOURCES})
target_include_directories(beams PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(beams PUBLIC Eigen3::Eigen SuiteSparse::CHOLMOD PRIVATE beamcontact_warnings)

file(GLOB_RECURSE FORMULATIONS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/formulations/*.cpp)
add_library(formulations STATIC ${FORMULATIONS_SOURCES})
target_link_libraries(formulations PUBLIC beams fcl ccd NLopt::nlopt_cxx PRIVATE beamcontact_warnings)

file(GLOB HARNESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/harness/*.cpp)
add_library(harness STATIC ${HARNESS_SOURCES})
target_link_libraries(harness PUBLIC formulations tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                      PRIVATE beamcontact_warnings)

add_executable(beamcontact ${CMAKE_SOURCE_DIR}/benchmarks/cli/main.cpp)
target_link_libraries(beamcontact PRIVATE harness CLI11::CLI11 beamcontact_warnings)
target_compile_definitions(beamcontact PRIVATE
  BEAMCONTACT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BEAMCONTACT_VERSION="${PROJECT_VERSION}")

if(BEAMCONTACT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
  file(GLOB MICRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/micro/*.cpp)
  if(MICRO_SOURCES)
    add_executable(micro_benchmarks ${MICRO_SOURCES})
    target_link_libraries(micro_benchmarks PRIVATE harness benchmark::benchmark beamcontact_warnings)
    target_compile_definitions(micro_benchmarks PRIVATE BEAMCONTACT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  endif()
endif()

if(BEAMCONTACT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED CONFIG)
  include(GoogleTest)
  # One executable per test file: tests/<folder>/<name>_test.cpp -> bin/<name>_test.
  file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
  foreach(test_source IN LISTS TEST_SOURCES)
    get_filename_component(test_name ${test_source} NAME_WE)
    add_executable(${test_name} ${test_source})
    target_link_libraries(${test_name} PRIVATE harness GTest::gtest_main GTest::gmock beamcontact_warnings)
    target_compile_definitions(${test_name} PRIVATE BEAMCONTACT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               BEAMCONTACT_BINARY_DIR="${CMAKE_BINARY_DIR}")
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  endforeach()
endif()
