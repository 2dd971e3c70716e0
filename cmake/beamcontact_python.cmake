# The Python interpreter the harness runs its plot script with: the first python3
# on PATH that can import matplotlib and numpy (on Debian the python3 first on PATH
# may be another installation without the distribution's packages). Sets
# BEAMCONTACT_PYTHON (empty if none; searched again at the next configure) and
# BEAMCONTACT_PYTHON_HAS_JSONSCHEMA and BEAMCONTACT_PYTHON_HAS_MESHIO (the VTU reader the
# ParaView-output test opens the files with).
function(beamcontact_find_python)
  if(BEAMCONTACT_PYTHON)
    return()
  endif()
  set(found "")
  set(has_jsonschema OFF)
  set(has_meshio OFF)
  string(REPLACE ":" ";" directories "$ENV{PATH}")
  foreach(directory IN LISTS directories)
    set(candidate "${directory}/python3")
    if(NOT EXISTS "${candidate}")
      continue()
    endif()
    execute_process(COMMAND "${candidate}" -c "import matplotlib, numpy"
                    RESULT_VARIABLE result OUTPUT_QUIET ERROR_QUIET)
    if(result EQUAL 0)
      set(found "${candidate}")
      execute_process(COMMAND "${candidate}" -c "import jsonschema"
                      RESULT_VARIABLE schema_result OUTPUT_QUIET ERROR_QUIET)
      if(schema_result EQUAL 0)
        set(has_jsonschema ON)
      endif()
      execute_process(COMMAND "${candidate}" -c "import meshio"
                      RESULT_VARIABLE meshio_result OUTPUT_QUIET ERROR_QUIET)
      if(meshio_result EQUAL 0)
        set(has_meshio ON)
      endif()
      break()
    endif()
  endforeach()
  if(found)
    message(STATUS "Python for plots and schema checks: ${found} (jsonschema: ${has_jsonschema}, meshio: ${has_meshio})")
  else()
    message(STATUS "No python3 with matplotlib and numpy on PATH: figures will not be made")
  endif()
  set(BEAMCONTACT_PYTHON "${found}" CACHE FILEPATH "python3 with matplotlib and numpy" FORCE)
  set(BEAMCONTACT_PYTHON_HAS_JSONSCHEMA ${has_jsonschema} CACHE BOOL "BEAMCONTACT_PYTHON imports jsonschema" FORCE)
  set(BEAMCONTACT_PYTHON_HAS_MESHIO ${has_meshio} CACHE BOOL "BEAMCONTACT_PYTHON imports meshio" FORCE)
endfunction()
