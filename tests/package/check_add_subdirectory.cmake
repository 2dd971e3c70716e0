# ctest package.add_subdirectory_configures: a parent project that pulls the source
# tree in with add_subdirectory() must configure, with the library targets defined
# and tests/benchmarks off by default (the project is not the top level there).
#   cmake -DPROJECT_SOURCE=... -DWORK_DIR=... -P this
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}/parent")
file(WRITE "${WORK_DIR}/parent/CMakeLists.txt" "
cmake_minimum_required(VERSION 3.25)
project(parent LANGUAGES CXX)
add_subdirectory(\"${PROJECT_SOURCE}\" beamcontact)
foreach(target beamcontact::beams beamcontact::formulations beamcontact::harness)
  if(NOT TARGET \${target})
    message(FATAL_ERROR \"missing target \${target}\")
  endif()
endforeach()
if(TARGET cli_test OR TARGET micro_benchmarks)
  message(FATAL_ERROR \"tests or benchmarks built in a sub-project\")
endif()
add_executable(parent_program main.cpp)
target_link_libraries(parent_program PRIVATE beamcontact::beams)
")
file(WRITE "${WORK_DIR}/parent/main.cpp" "#include \"beams/rotation.hpp\"\nint main() { return bc::skew(bc::Vec3(1, 2, 3)).trace() == 0.0 ? 0 : 1; }\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S "${WORK_DIR}/parent" -B "${WORK_DIR}/build" -G Ninja
                RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "configuring a parent project with add_subdirectory failed:\n${output}")
endif()
