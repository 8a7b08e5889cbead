# Compiles every IDL file of a tree with one IDL compiler and fails on any
# warning or error it prints, naming the file and the line.
#
#   cmake -DTOOL=fastddsgen|idlc -DPROGRAM=<compiler> -DIDL_DIR=<dir>
#         -DWORK_DIR=<scratch dir> -P check_idl.cmake
#
# The files are IDL_DIR/*.idl and IDL_DIR/px4/*.idl, each compiled on its own
# into WORK_DIR/<tool>/<name> (emptied first), with IDL_DIR on the include path.
#   fastddsgen (no -cs): a run prints "Loading templates...", then per file it
#     reads (the file and those it includes) "Processing the file ...",
#     "Generating ... files..." and "Adding project: ..."; any other line
#     (its "WARNING (File ..., Line ...)", its errors, a Java exception) is a
#     problem, as is a non-zero exit.
#   idlc: prints nothing on success; any line on stdout or stderr (such as
#     "No default extensibility provided") is a problem, as is a non-zero exit.
cmake_minimum_required(VERSION 3.22)
foreach(var TOOL PROGRAM IDL_DIR WORK_DIR)
  if(NOT ${var})
    message(FATAL_ERROR "check_idl: pass -D${var}=...")
  endif()
endforeach()
if(NOT TOOL STREQUAL "fastddsgen" AND NOT TOOL STREQUAL "idlc")
  message(FATAL_ERROR "check_idl: TOOL must be fastddsgen or idlc, not '${TOOL}'")
endif()

file(GLOB files RELATIVE "${IDL_DIR}" "${IDL_DIR}/*.idl" "${IDL_DIR}/px4/*.idl")
list(SORT files)
list(LENGTH files count)
if(count EQUAL 0)
  message(FATAL_ERROR "check_idl: no .idl files in ${IDL_DIR}")
endif()

string(ASCII 27 esc)
set(normal_fastddsgen_line
    "^(Loading templates[.][.][.]|Processing the file .*[.][.][.]|Generating .* files[.][.][.]|Adding project: .*)$")
set(problems 0)
set(bad_files 0)
foreach(f IN LISTS files)
  string(REGEX REPLACE "[.]idl$" "" stem "${f}")
  set(out_dir "${WORK_DIR}/${TOOL}/${stem}")
  file(REMOVE_RECURSE "${out_dir}")
  file(MAKE_DIRECTORY "${out_dir}")
  if(TOOL STREQUAL "fastddsgen")
    set(command "${PROGRAM}" -replace -I "${IDL_DIR}" -d "${out_dir}" "${IDL_DIR}/${f}")
  else()
    set(command "${PROGRAM}" -I "${IDL_DIR}" -o "${out_dir}" "${IDL_DIR}/${f}")
  endif()
  execute_process(COMMAND ${command} WORKING_DIRECTORY "${out_dir}" RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  # Both streams, without colour, line by line (split by hand: a CMake list
  # would mangle lines holding ';' or brackets).
  set(text "${out}\n${err}")
  string(REGEX REPLACE "${esc}\\[[0-9;]*m" "" text "${text}")
  string(REPLACE "\r" "" text "${text}")
  set(file_problems 0)
  if(NOT rc EQUAL 0)
    message("check_idl: ${TOOL}: ${f}: exit status ${rc}")
    math(EXPR file_problems "${file_problems} + 1")
  endif()
  while(NOT text STREQUAL "")
    string(FIND "${text}" "\n" nl)
    if(nl EQUAL -1)
      set(line "${text}")
      set(text "")
    else()
      string(SUBSTRING "${text}" 0 ${nl} line)
      math(EXPR rest "${nl} + 1")
      string(SUBSTRING "${text}" ${rest} -1 text)
    endif()
    string(STRIP "${line}" line)
    if(line STREQUAL "")
      continue()
    endif()
    if(TOOL STREQUAL "fastddsgen" AND line MATCHES "${normal_fastddsgen_line}")
      continue()
    endif()
    message("check_idl: ${TOOL}: ${f}: ${line}")
    math(EXPR file_problems "${file_problems} + 1")
  endwhile()
  if(file_problems GREATER 0)
    math(EXPR problems "${problems} + ${file_problems}")
    math(EXPR bad_files "${bad_files} + 1")
  endif()
endforeach()

if(problems GREATER 0)
  message("check_idl: ${TOOL}: ${bad_files} of ${count} files of ${IDL_DIR} print warnings or errors (${problems} lines)")
  message(FATAL_ERROR "check_idl: ${TOOL} does not compile the IDL cleanly")
endif()
message(STATUS "check_idl: ${TOOL}: ${count} files of ${IDL_DIR} compile without a warning")
