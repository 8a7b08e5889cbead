# The dependency rules of Tandem's code, and their check.
#
#   cmake -DROOT=<source tree> [-DVERBOSE=ON] -P tests/tools/check_dependencies.cmake
# (VERBOSE: also print the rule each file falls under)
#
# The table below is the one written statement of which code may include
# which (the top-level CMakeLists.txt points here); ctest runs this script
# over the tree as Dependencies.IncludesFollowTheWrittenDirection. It reads
# every C++ file of ROOT (.hpp, .cpp, .h, .cc, .cxx, .ipp and their .in
# templates; not build trees, nor hidden folders), takes its #include "..."
# and #include <...> lines, and fails naming the file, the line and the rule
# an include breaks. Written in CMake so that it needs nothing beyond the
# build's own tools.
#
# In short, as the targets link:
#   tandem_msgs (idl/) <- tandem_core (shared/core) <- tandem_dds (shared/dds)
#   tandem_core <- tandem_sim (sim/)    tandem_core <- tandem_tracking (shared/tracking)
#   tandem_tracking <- tandem_usv (usv_node/)
#   tandem_core <- tandem_uav (uav_node/)
#   tandem_core <- tandem_otter_bridge (bridges/otter/)
#   tandem_dds <- tandem_px4_bridge (bridges/px4/)
#   executables (sim_node, uav_node, usv_node, the bridges) link a library plus
#   tandem_dds.
# and by file:
#   - shared/core includes nothing of the project but itself (no DDS, sim,
#     usv or uav code);
#   - the algorithm libraries (shared/tracking, usv_node/planning,
#     optimisation, control, uav_node/perception) and the middleware-free parts of sim/, usv_node/,
#     uav_node/ and bridges/otter/ include neither DDS headers (fastdds/,
#     fastrtps/, fastcdr/), nor generated message types (idl/'s Name.h,
#     NamePubSubTypes.h, tandem_msgs/...), nor shared/dds, nor a file that
#     does (their node's DDS-facing files);
#   - the nodes never include each other: sim/ includes no usv_node/,
#     uav_node/ or bridges/ code, usv_node/ none of sim/, uav_node/ or
#     bridges/, and so on;
#   - only tests/ and bench/ include tests/ or bench/ code.
#
# The table: one rule per group of files, the first whose pattern matches a
# file's path (from the root) holds. Columns, separated by '|':
#   name | what it is (targets) | files: regular expressions, any of | may include
# "may include" lists rule names; two more name what is not project code:
#   middleware  Fast DDS / Fast CDR headers (fastdds/, fastrtps/, fastcdr/)
#   messages    generated message types (tandem_msgs: idl/*.idl and idl/px4/)
# and * allows everything. A file of the tree that no rule covers is an error
# too: a new folder gets its row here.
cmake_minimum_required(VERSION 3.22)
set(TANDEM_DEPENDENCY_RULES
  # The middleware-free core.
  "core         | tandem_core                          | ^shared/core/                    | core"
  # The DDS layer.
  "dds          | tandem_dds                           | ^shared/dds/                     | core dds messages middleware"
  # The multi-target tracker: middleware-free, on the core.
  "tracking     | tandem_tracking                      | ^shared/tracking/                | core tracking"
  # sim/: the node's DDS-facing files (node class, main, configuration,
  # runtime, message conversions, PX4 topic emulation), then the rest.
  "sim_dds      | tandem_sim_dds, tandem_sim_config, tandem_sim_node, sim_node | ^sim/sim_node ^sim/sim_messages[.] ^sim/px4_emulator[.] | core dds messages middleware sim sim_dds"
  "sim          | tandem_sim, middleware-free          | ^sim/                            | core sim"
  # usv_node/: the algorithm libraries, the node's DDS-facing files, the rest.
  "planning     | tandem_planning                      | ^usv_node/planning/              | core planning"
  "optimisation | tandem_optimisation                  | ^usv_node/optimisation/          | core planning optimisation"
  "control      | tandem_control                       | ^usv_node/control/               | core planning control"
  "usv_dds      | tandem_usv_config, usv_node          | ^usv_node/usv_node ^usv_node/usv_messages[.] | core dds messages middleware tracking planning optimisation control usv usv_dds"
  "usv          | tandem_usv, middleware-free          | ^usv_node/                       | core tracking planning optimisation control usv"
  # uav_node/: the same.
  "perception   | tandem_perception                    | ^uav_node/perception/            | core perception"
  "uav_dds      | tandem_uav_dds, tandem_uav_config, uav_node | ^uav_node/uav_node ^uav_node/camera_frame_source[.] | core dds messages middleware perception uav uav_dds"
  "uav          | tandem_uav, middleware-free          | ^uav_node/                       | core uav"
  # The bridges: the Otter's DDS-facing files, its middleware-free link; PX4's.
  "otter_dds    | otter_bridge: node class, main, configuration | ^bridges/otter/otter_bridge      | core dds messages middleware otter otter_dds"
  "otter        | tandem_otter_bridge: otter_link, middleware-free | ^bridges/otter/ | core otter"
  "px4          | tandem_px4_bridge, px4_bridge        | ^bridges/px4/                    | core dds messages middleware px4"
  # On top of everything: tools, then tests and benchmarks.
  "tools        | tools/: report, recorder, runner, experiments | ^tools/         | core dds messages middleware sim_dds sim tracking planning optimisation control usv_dds usv perception uav_dds uav otter_dds otter px4 tools"
  "tests        | tests/                               | ^tests/                          | *"
  "bench        | bench/                               | ^bench/                          | *"
)
set(TANDEM_DEPENDENCY_EXTRA_NAMES
  "middleware   | Fast DDS / Fast CDR headers"
  "messages     | generated message types: tandem_msgs, from idl/"
)

set(script_name "check_dependencies")
set(table_at "the table in tests/tools/check_dependencies.cmake")

if(NOT DEFINED ROOT OR NOT IS_DIRECTORY "${ROOT}")
  message(FATAL_ERROR "${script_name}: pass the source tree: cmake -DROOT=<dir> -P ${CMAKE_CURRENT_LIST_FILE}")
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE)

# --- the table, parsed --------------------------------------------------------
set(rule_names)
foreach(row IN LISTS TANDEM_DEPENDENCY_RULES TANDEM_DEPENDENCY_EXTRA_NAMES)
  string(REPLACE "|" ";" cols "${row}")
  set(fields)
  foreach(col IN LISTS cols)
    string(STRIP "${col}" col)
    list(APPEND fields "${col}")
  endforeach()
  list(GET fields 0 name)
  list(GET fields 1 what_${name})
  list(LENGTH fields n)
  if(n EQUAL 4)
    list(GET fields 2 patterns)
    list(GET fields 3 allowed)
    separate_arguments(patterns_${name} UNIX_COMMAND "${patterns}")
    separate_arguments(allowed_${name} UNIX_COMMAND "${allowed}")
    list(APPEND rule_names ${name})
  elseif(NOT n EQUAL 2)
    message(FATAL_ERROR "${script_name}: a row of the table does not have 4 columns: ${row}")
  endif()
endforeach()
# Every name a rule allows must be a rule (or an extra name, or *).
foreach(name IN LISTS rule_names)
  foreach(other IN LISTS allowed_${name})
    if(NOT other STREQUAL "*" AND NOT DEFINED what_${other})
      message(FATAL_ERROR "${script_name}: rule '${name}' allows '${other}', which is no rule")
    endif()
  endforeach()
endforeach()

# The rule whose patterns match `path` (relative to ROOT), or "".
function(rule_of path out)
  foreach(name IN LISTS rule_names)
    foreach(pattern IN LISTS patterns_${name})
      if(path MATCHES "${pattern}")
        set(${out} "${name}" PARENT_SCOPE)
        return()
      endif()
    endforeach()
  endforeach()
  set(${out} "" PARENT_SCOPE)
endfunction()

# --- the files ----------------------------------------------------------------
set(extensions hpp cpp h cc cxx hh hxx ipp)
set(globs)
foreach(ext IN LISTS extensions)
  list(APPEND globs "*.${ext}" "*.${ext}.in")
endforeach()

file(GLOB top_entries LIST_DIRECTORIES true RELATIVE "${ROOT}" "${ROOT}/*")
set(project_folders)
set(files)
foreach(entry IN LISTS top_entries)
  if(entry MATCHES "^[.]")
    continue()
  endif()
  if(IS_DIRECTORY "${ROOT}/${entry}")
    # Build trees (build/, build-asan/, or any folder CMake configured).
    if(entry MATCHES "^build" OR EXISTS "${ROOT}/${entry}/CMakeCache.txt")
      continue()
    endif()
    list(APPEND project_folders "${entry}")
    set(entry_globs)
    foreach(g IN LISTS globs)
      list(APPEND entry_globs "${ROOT}/${entry}/${g}")
    endforeach()
    file(GLOB_RECURSE found RELATIVE "${ROOT}" ${entry_globs})
    # Build trees further down, should someone configure one there.
    file(GLOB_RECURSE caches RELATIVE "${ROOT}" "${ROOT}/${entry}/CMakeCache.txt")
    foreach(cache IN LISTS caches)
      get_filename_component(tree "${cache}" DIRECTORY)
      list(FILTER found EXCLUDE REGEX "^${tree}/")
    endforeach()
    list(APPEND files ${found})
  else()
    foreach(ext IN LISTS extensions)
      if(entry MATCHES "[.]${ext}(\\.in)?$")
        list(APPEND files "${entry}")
      endif()
    endforeach()
  endif()
endforeach()
list(REMOVE_DUPLICATES files)
list(SORT files)

# Generated message types: Name.h, NamePubSubTypes.h, NameCdrAux.hpp/.ipp,
# NameTypeObject.h for every idl/**/Name.idl, bare or under tandem_msgs/.
file(GLOB_RECURSE idl_files "${ROOT}/idl/*.idl")
set(message_names)
foreach(idl IN LISTS idl_files)
  get_filename_component(stem "${idl}" NAME_WE)
  list(APPEND message_names "${stem}")
endforeach()
set(messages_regex "^tandem_msgs/")
if(message_names)
  list(JOIN message_names "|" alternatives)
  set(messages_regex "^(tandem_msgs/)?(${alternatives})(PubSubTypes|CdrAux|TypeObject)?[.](h|hpp|ipp)$|^tandem_msgs/")
endif()

# --- the check ----------------------------------------------------------------
# The kind of an included path `inc` (as written) seen from `file`: a rule
# name, "middleware", "messages", "unknown" (project code no rule covers) or
# "" (outside the project: the standard library, Eigen, OpenCV, ...). For
# project code, <out>_path is the path from the root.
function(kind_of_include file inc quoted out)
  if(inc MATCHES "^(fastdds|fastrtps|fastcdr)/")
    set(${out} middleware PARENT_SCOPE)
    return()
  endif()
  if(inc MATCHES "${messages_regex}")
    set(${out} messages PARENT_SCOPE)
    return()
  endif()
  set(path "${inc}")
  if(quoted)
    # "..." is looked up beside the including file first.
    get_filename_component(dir "${file}" DIRECTORY)
    if(dir AND EXISTS "${ROOT}/${dir}/${inc}")
      cmake_path(SET path NORMALIZE "${dir}/${inc}")
    endif()
  endif()
  string(REGEX MATCH "^[^/]+" first "${path}")
  list(FIND project_folders "${first}" in_project)
  if(in_project EQUAL -1 AND NOT EXISTS "${ROOT}/${path}")
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  rule_of("${path}" rule)
  if(rule STREQUAL "")
    set(rule unknown)
  endif()
  set(${out} "${rule}" PARENT_SCOPE)
  set(${out}_path "${path}" PARENT_SCOPE)
endfunction()

# Line number of the `nth` (0-based) occurrence of `text` in `file`.
function(line_of file text nth out)
  file(READ "${ROOT}/${file}" content)
  set(before 0)
  foreach(i RANGE ${nth})
    string(FIND "${content}" "${text}" at)
    if(at EQUAL -1)
      set(${out} "?" PARENT_SCOPE)
      return()
    endif()
    string(SUBSTRING "${content}" 0 ${at} head)
    string(REGEX REPLACE "[^\n]" "" newlines "${head}")
    string(LENGTH "${newlines}" n)
    math(EXPR before "${before} + ${n}")
    string(LENGTH "${text}" len)
    math(EXPR next "${at} + ${len}")
    string(SUBSTRING "${content}" ${next} -1 content)
  endforeach()
  math(EXPR line "${before} + 1")
  set(${out} ${line} PARENT_SCOPE)
endfunction()

function(describe name out)
  if(name STREQUAL "unknown")
    set(${out} "project code no rule covers" PARENT_SCOPE)
  else()
    set(${out} "${name} (${what_${name}})" PARENT_SCOPE)
  endif()
endfunction()

set(problems 0)
set(report "")
set(checked_includes 0)
foreach(file IN LISTS files)
  rule_of("${file}" rule)
  if(rule STREQUAL "")
    string(APPEND report "${file}: no rule covers this file: give its folder a row in ${table_at}\n")
    math(EXPR problems "${problems} + 1")
    continue()
  endif()
  if(VERBOSE)
    message(STATUS "${rule}: ${file}")
  endif()
  file(STRINGS "${ROOT}/${file}" lines ENCODING UTF-8
       REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"][^>\"]+[>\"]")
  set(seen)
  foreach(line IN LISTS lines)
    string(REGEX MATCH "^[ \t]*#[ \t]*include[ \t]*([<\"])([^>\"]+)[>\"]" directive "${line}")
    set(delimiter "${CMAKE_MATCH_1}")
    set(inc "${CMAKE_MATCH_2}")
    # Which occurrence of this very line it is (for its line number).
    set(nth 0)
    foreach(s IN LISTS seen)
      if(s STREQUAL line)
        math(EXPR nth "${nth} + 1")
      endif()
    endforeach()
    list(APPEND seen "${line}")
    set(quoted FALSE)
    if(delimiter STREQUAL "\"")
      set(quoted TRUE)
    endif()
    unset(kind_path)
    kind_of_include("${file}" "${inc}" ${quoted} kind)
    if(kind STREQUAL "")
      continue()
    endif()
    math(EXPR checked_includes "${checked_includes} + 1")
    if("*" IN_LIST allowed_${rule} OR kind IN_LIST allowed_${rule})
      continue()
    endif()
    line_of("${file}" "${directive}" ${nth} at_line)
    describe(${kind} kind_text)
    list(JOIN allowed_${rule} ", " allowed_text)
    string(STRIP "${directive}" directive)
    if(DEFINED kind_path AND NOT kind_path STREQUAL inc)
      string(APPEND directive " (${kind_path})")
    endif()
    string(APPEND report
      "${file}:${at_line}: ${directive}: includes ${kind_text}; "
      "rule '${rule}' (${what_${rule}}) may include only: ${allowed_text}\n")
    math(EXPR problems "${problems} + 1")
  endforeach()
endforeach()

list(LENGTH files file_count)
if(problems GREATER 0)
  # One message, so the lines stay in order on one stream.
  message("${report}")
  if(problems EQUAL 1)
    set(noun "problem")
  else()
    set(noun "problems")
  endif()
  message(FATAL_ERROR "${script_name}: ${problems} ${noun} in ${file_count} files: "
                      "the rules are ${table_at}")
endif()
message(STATUS "${script_name}: ${file_count} files, ${checked_includes} project includes, "
               "all as ${table_at} allows")
