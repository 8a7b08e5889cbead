# Checks that every C++ source under ROOT follows the .clang-format beside
# it (clang-format --dry-run --Werror), and names the files that do not.
# Usage: cmake -DROOT=<tree> [-DCLANG_FORMAT=<program>] -P check_format.cmake
# Skipped: build trees (any folder with a CMakeCache.txt, or named build*),
# hidden folders and tests/tools/dependency_fixture (its files are the
# dependency check's on purpose).
if(NOT ROOT)
  message(FATAL_ERROR "check_format: pass -DROOT=<tree>")
endif()
if(NOT CLANG_FORMAT)
  find_program(CLANG_FORMAT NAMES clang-format clang-format-14)
endif()
if(NOT CLANG_FORMAT)
  message(FATAL_ERROR "check_format: clang-format not found (Debian package clang-format, scripts/install_deps.sh)")
endif()

file(GLOB_RECURSE candidates RELATIVE "${ROOT}" "${ROOT}/*.cpp" "${ROOT}/*.hpp" "${ROOT}/*.h")
set(files "")
foreach(f IN LISTS candidates)
  if(f MATCHES "(^|/)(build[^/]*|\\.[^/]+)/" OR f MATCHES "^tests/tools/dependency_fixture/")
    continue()
  endif()
  # A folder inside a build tree (its CMakeCache.txt in a parent).
  get_filename_component(dir "${ROOT}/${f}" DIRECTORY)
  set(in_build FALSE)
  while(NOT dir STREQUAL "${ROOT}" AND NOT dir STREQUAL "/")
    if(EXISTS "${dir}/CMakeCache.txt")
      set(in_build TRUE)
      break()
    endif()
    get_filename_component(dir "${dir}" DIRECTORY)
  endwhile()
  if(NOT in_build)
    list(APPEND files "${f}")
  endif()
endforeach()
list(LENGTH files count)
if(count EQUAL 0)
  message(FATAL_ERROR "check_format: no C++ sources under ${ROOT}")
endif()

set(bad "")
foreach(f IN LISTS files)
  execute_process(COMMAND "${CLANG_FORMAT}" --dry-run --Werror "${f}"
                  WORKING_DIRECTORY "${ROOT}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    list(APPEND bad "${f}")
  endif()
endforeach()
if(bad)
  list(LENGTH bad nbad)
  string(REPLACE ";" "\n  " listing "${bad}")
  message(FATAL_ERROR "check_format: ${nbad} of ${count} files differ from .clang-format "
                      "(run clang-format -i on them):\n  ${listing}")
endif()
message(STATUS "check_format: ${count} files follow .clang-format")
