# ctest style.clang_format: every tracked C++ file satisfies .clang-format.
#   cmake -DSOURCE_DIR=... -DCLANG_FORMAT=... -P this
execute_process(COMMAND git -C "${SOURCE_DIR}" ls-files "*.cpp" "*.hpp"
                OUTPUT_VARIABLE files RESULT_VARIABLE result OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "git ls-files failed in ${SOURCE_DIR}")
endif()
string(REPLACE "\n" ";" files "${files}")
list(TRANSFORM files PREPEND "${SOURCE_DIR}/")
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run -Werror ${files}
                RESULT_VARIABLE result ERROR_VARIABLE errors)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "files not formatted by .clang-format (run clang-format -i on them):\n${errors}")
endif()
