cmake_minimum_required(VERSION 3.25)
project(beamcontact VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Benchmark harness for beam-to-beam contact formulations")

# Research benchmark harness for beam-to-beam contact formulations.
# Dependencies run one way: harness (benchmarks/) -> formulations -> beams.
# Works as the top-level project and through add_subdirectory(); only the
# project's own paths (PROJECT_SOURCE_DIR, PROJECT_BINARY_DIR) are used.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

option(BEAMCONTACT_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(BEAMCONTACT_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(BEAMCONTACT_WERROR "Treat warnings in the project's own code as errors (CI turns it on)" OFF)
option(BEAMCONTACT_FUZZ "Build the libFuzzer target of the scene reader (clang only)" OFF)
set(BEAMCONTACT_SANITIZE "" CACHE STRING
    "Sanitizers for every project target: empty, address, undefined or address,undefined")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(${PROJECT_SOURCE_DIR}/cmake/beamcontact_python.cmake)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(ccd REQUIRED CONFIG)
find_package(fcl 0.7 REQUIRED CONFIG)
find_package(tomlplusplus REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)
find_package(ZLIB REQUIRED)
# NLopt installs a C-only and a C++ config under the same name: pin the C++ one.
find_package(NLopt 2.7 REQUIRED CONFIG HINTS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx")
include(${PROJECT_SOURCE_DIR}/cmake/beamcontact_cholmod.cmake)
beamcontact_find_python()

# Installed layout: headers under include/beamcontact/, data (scenes, suites, plot
# script, schemas) under share/beamcontact/.
set(BEAMCONTACT_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/beamcontact)
set(BEAMCONTACT_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/beamcontact)
set(BEAMCONTACT_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/beamcontact)

# Warning and sanitizer flags for the project's own code only (third-party headers
# come in as SYSTEM includes through their imported targets).
add_library(beamcontact_flags INTERFACE)
target_compile_options(beamcontact_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${BEAMCONTACT_WERROR}>:-Werror>)
if(BEAMCONTACT_SANITIZE)
  string(REPLACE ";" "," sanitizers "${BEAMCONTACT_SANITIZE}")
  target_compile_options(beamcontact_flags INTERFACE -fsanitize=${sanitizers}
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(beamcontact_flags INTERFACE -fsanitize=${sanitizers})
endif()
# libFuzzer (BEAMCONTACT_FUZZ=ON) needs clang; the coverage instrumentation goes on the
# harness library, which holds the scene reader, further below.
if(BEAMCONTACT_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "BEAMCONTACT_FUZZ=ON needs clang (-DCMAKE_CXX_COMPILER=clang++), "
                      "found ${CMAKE_CXX_COMPILER_ID}")
endif()

# Build provenance: version, build type, compiler and plot interpreter at configure
# time; the git commit at every build (rewritten only when it changes).
set(BEAMCONTACT_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
configure_file(${PROJECT_SOURCE_DIR}/cmake/build_config.hpp.in
               ${BEAMCONTACT_GENERATED_DIR}/beamcontact_build_config.hpp @ONLY)
add_custom_target(beamcontact_build_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUTPUT=${BEAMCONTACT_GENERATED_DIR}/beamcontact_build_commit.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${BEAMCONTACT_GENERATED_DIR}/beamcontact_build_commit.hpp
  COMMENT "Recording the git commit of the build" VERBATIM)

# One static library per layer; sources are globbed so adding a file needs no
# CMake change. Exported as beamcontact::beams, ::formulations, ::harness.
function(beamcontact_library target output_name)
  add_library(${target} STATIC ${ARGN})
  add_library(beamcontact::${target} ALIAS ${target})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output_name} EXPORT_NAME ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${BEAMCONTACT_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:beamcontact_flags>)
  if(BEAMCONTACT_SANITIZE)
    # Instrumented libraries need the sanitizer runtime in whatever links them.
    string(REPLACE ";" "," sanitizers "${BEAMCONTACT_SANITIZE}")
    target_link_options(${target} INTERFACE -fsanitize=${sanitizers})
  endif()
endfunction()

file(GLOB BEAMS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/beams/*.cpp)
beamcontact_library(beams beamcontact_beams ${BEAMS_SOURCES})
target_link_libraries(beams PUBLIC Eigen3::Eigen SuiteSparse::CHOLMOD)

file(GLOB_RECURSE FORMULATIONS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/formulations/*.cpp)
beamcontact_library(formulations beamcontact_formulations ${FORMULATIONS_SOURCES})
target_link_libraries(formulations PUBLIC beams PRIVATE fcl ccd NLopt::nlopt_cxx)

file(GLOB HARNESS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/benchmarks/harness/*.cpp)
beamcontact_library(harness beamcontact_harness ${HARNESS_SOURCES})
target_link_libraries(harness PUBLIC formulations PRIVATE tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json ZLIB::ZLIB)
target_include_directories(harness PRIVATE ${BEAMCONTACT_GENERATED_DIR})
add_dependencies(harness beamcontact_build_commit)
# libFuzzer's coverage guidance: the scene reader's library only (instrumenting every
# target cost an eighth of the sanitizer build's compile time and guided nothing more);
# the fuzz target alone links the fuzzer's main (tests/CMakeLists.txt).
if(BEAMCONTACT_FUZZ)
  target_compile_options(harness PRIVATE -fsanitize=fuzzer-no-link)
endif()

# The standard and third-party headers most sources of a layer include, parsed once
# per library into a precompiled header instead of once per source file (about a tenth
# off a clean Release build: GCC's time there is mostly template instantiation, which
# stays). PRIVATE: nothing of it reaches the installed targets; the tests' header
# (tests/CMakeLists.txt) starts from the same list. -DCMAKE_DISABLE_PRECOMPILE_HEADERS=ON
# turns them off.
set(BEAMCONTACT_COMMON_HEADERS <algorithm> <array> <cmath> <limits> <numbers> <optional> <stdexcept>
    <string> <utility> <vector> <Eigen/Dense>)
target_precompile_headers(beams PRIVATE ${BEAMCONTACT_COMMON_HEADERS} <Eigen/Sparse>)
target_precompile_headers(formulations PRIVATE ${BEAMCONTACT_COMMON_HEADERS})
target_precompile_headers(harness PRIVATE ${BEAMCONTACT_COMMON_HEADERS} <filesystem> <fstream> <map>
                          <sstream> <nlohmann/json.hpp>)

add_executable(beamcontact ${PROJECT_SOURCE_DIR}/benchmarks/cli/main.cpp)
target_link_libraries(beamcontact PRIVATE harness CLI11::CLI11 beamcontact_flags)

# The data the programs look up at run time in <prefix>/share/beamcontact. The build
# tree mirrors that layout with links into the source tree, so the programs find
# their data the same way built and installed (bc::data_directory()).
set(BEAMCONTACT_DATA_FOLDERS
    "scenes=benchmarks/scenes" "suites=benchmarks/suites" "plots=benchmarks/plots"
    "schemas=docs/schemas")
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/${BEAMCONTACT_INSTALL_DATADIR})
foreach(entry IN LISTS BEAMCONTACT_DATA_FOLDERS)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 name)
  list(GET pair 1 source)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${source})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${source}
         ${PROJECT_BINARY_DIR}/${BEAMCONTACT_INSTALL_DATADIR}/${name} SYMBOLIC)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/${source}/ DESTINATION ${BEAMCONTACT_INSTALL_DATADIR}/${name}
            PATTERN "__pycache__" EXCLUDE)
  endif()
endforeach()

if(BEAMCONTACT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED CONFIG)
  file(GLOB MICRO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/benchmarks/micro/*.cpp)
  add_executable(micro_benchmarks ${MICRO_SOURCES})
  target_link_libraries(micro_benchmarks PRIVATE harness benchmark::benchmark beamcontact_flags)
  install(TARGETS micro_benchmarks RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Installation and the exported CMake package.
install(TARGETS beams formulations harness EXPORT beamcontactTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS beamcontact RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(folder beams formulations benchmarks/harness)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${BEAMCONTACT_INSTALL_INCLUDEDIR}/${folder}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*_internal.hpp" EXCLUDE)
endforeach()
install(EXPORT beamcontactTargets NAMESPACE beamcontact:: DESTINATION ${BEAMCONTACT_INSTALL_CMAKEDIR})
set(BEAMCONTACT_CONFIG_EXTRA_DEPENDENCIES "")
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/beamcontactConfig.cmake.in
  ${PROJECT_BINARY_DIR}/beamcontactConfig.cmake
  INSTALL_DESTINATION ${BEAMCONTACT_INSTALL_CMAKEDIR}
  PATH_VARS BEAMCONTACT_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/beamcontactConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/beamcontactConfig.cmake
        ${PROJECT_BINARY_DIR}/beamcontactConfigVersion.cmake
        ${PROJECT_SOURCE_DIR}/cmake/beamcontact_cholmod.cmake
        DESTINATION ${BEAMCONTACT_INSTALL_CMAKEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(BEAMCONTACT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
