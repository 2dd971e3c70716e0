# ctest package.installed_tree_consumer: install the build into WORK_DIR/install,
# build tests/package/consumer against it with find_package(beamcontact), run the
# consumer, and run the installed program on its installed data (scenes, suites).
#   cmake -DBUILD_DIR=... -DCONSUMER_SOURCE=... -DWORK_DIR=... -DBUILD_TYPE=...
#         -DCXX_COMPILER=... -P this
# The consumer is built with the compiler of the build (a sanitizer build's libraries
# need that compiler's sanitizer runtime).
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}):\n${output}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${WORK_DIR}")
set(prefix "${WORK_DIR}/install")
run_step("install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(installed
    bin/beamcontact
    include/beamcontact/beams/model.hpp
    include/beamcontact/formulations/contact_formulation.hpp
    include/beamcontact/benchmarks/harness/scene.hpp
    lib/cmake/beamcontact/beamcontactConfig.cmake
    share/beamcontact/scenes/paper/cantilever_case1.toml
    share/beamcontact/schemas/summary.schema.json
    share/beamcontact/schemas/suite.schema.json
    share/beamcontact/suites/default.toml
    share/beamcontact/plots/suite_figures.py)
  if(NOT EXISTS "${prefix}/${installed}")
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()

set(compiler_option "")
if(CXX_COMPILER)
  set(compiler_option "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}")
endif()
run_step("configure the consumer" ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE}" -B "${WORK_DIR}/consumer"
         -G Ninja -DCMAKE_BUILD_TYPE=${BUILD_TYPE} "-DCMAKE_PREFIX_PATH=${prefix}" ${compiler_option})
run_step("build the consumer" ${CMAKE_COMMAND} --build "${WORK_DIR}/consumer")
run_step("run the consumer" "${WORK_DIR}/consumer/beamcontact_consumer")
message(STATUS "${step_output}")

# The installed program finds the installed data: `check` a shipped scene by its
# installed path, and run a suite by name (it must not need the source tree).
run_step("installed beamcontact check"
         "${prefix}/bin/beamcontact" check "${prefix}/share/beamcontact/scenes/paper/cantilever_case1.toml")
run_step("installed beamcontact bench"
         "${prefix}/bin/beamcontact" bench validation --out "${WORK_DIR}/results/validation"
         --runs "${WORK_DIR}/runs/validation" --no-figures)
foreach(written README.md runs.csv table.tex)
  if(NOT EXISTS "${WORK_DIR}/results/validation/${written}")
    message(FATAL_ERROR "the installed bench wrote no results/validation/${written}")
  endif()
endforeach()
