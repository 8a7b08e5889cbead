# libFuzzer targets, built with clang (GCC has no libFuzzer) straight from
# the sources they fuzz, with AddressSanitizer and UBSan. The suite runs each
# briefly from its seed corpus; longer runs:
#   build/tests/fuzz/nmea_fuzz -runs=1000000 -max_len=512 $(mktemp -d) tests/fuzz/nmea_corpus
find_program(TANDEM_CLANGXX NAMES clang++ clang++-14)
if(NOT TANDEM_CLANGXX)
  message(WARNING "clang++ not found: the fuzz targets are not built (scripts/install_deps.sh installs clang)")
  return()
endif()

set(nmea_fuzz ${CMAKE_CURRENT_BINARY_DIR}/nmea_fuzz)
set(nmea_fuzz_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/nmea_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/shared/core/nmea.cpp
  ${PROJECT_SOURCE_DIR}/shared/core/geodesy.cpp)
add_custom_command(
  OUTPUT ${nmea_fuzz}
  COMMAND ${TANDEM_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -I${PROJECT_SOURCE_DIR} ${nmea_fuzz_sources}
          ${GeographicLib_LIBRARIES} -o ${nmea_fuzz}
  DEPENDS ${nmea_fuzz_sources} ${PROJECT_SOURCE_DIR}/shared/core/nmea.hpp ${PROJECT_SOURCE_DIR}/shared/core/geodesy.hpp
  COMMENT "Building the NMEA fuzz target with clang (libFuzzer, ASan, UBSan)"
  VERBATIM)
add_custom_target(nmea_fuzz ALL DEPENDS ${nmea_fuzz})

# 200,000 inputs from the seed corpus (a few seconds); new inputs and any
# crash go to a temporary folder, not into the source tree.
add_test(NAME NmeaFuzz.TwoHundredThousandInputsWithoutACrash
  COMMAND sh -c "d=$(mktemp -d) && \"$0\" -runs=200000 -max_len=512 -seed=1 -artifact_prefix=$d/ $d \"$1\"; rc=$?; ls $d/crash-* 2>/dev/null && cat $d/crash-* | od -c | head; rm -rf $d; exit $rc"
          ${nmea_fuzz} ${CMAKE_CURRENT_SOURCE_DIR}/nmea_corpus)
set_tests_properties(NmeaFuzz.TwoHundredThousandInputsWithoutACrash PROPERTIES LABELS unit TIMEOUT 120)

# ObstacleCloud bytes from the network, decoded (Fast CDR) and checked as
# usv_node checks them. Its seeds are written at test time (dds_probe).
set(cloud_fuzz ${CMAKE_CURRENT_BINARY_DIR}/cloud_fuzz)
set(msgs_dir ${PROJECT_BINARY_DIR}/idl/tandem_msgs)
set(cloud_fuzz_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/cloud_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/usv_node/input_validation.cpp
  ${msgs_dir}/ObstacleCloud.cxx
  ${msgs_dir}/MessageHeader.cxx)
add_custom_command(
  OUTPUT ${cloud_fuzz}
  COMMAND ${TANDEM_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -I${PROJECT_SOURCE_DIR} -I${msgs_dir} ${cloud_fuzz_sources}
          -lfastcdr -o ${cloud_fuzz}
  DEPENDS ${cloud_fuzz_sources} ${PROJECT_SOURCE_DIR}/usv_node/input_validation.hpp tandem_msgs
  COMMENT "Building the ObstacleCloud fuzz target with clang (libFuzzer, ASan, UBSan)"
  VERBATIM)
add_custom_target(cloud_fuzz ALL DEPENDS ${cloud_fuzz})
add_test(NAME CloudFuzz.TwoHundredThousandInputsWithoutACrash
  COMMAND sh -c "d=$(mktemp -d) && mkdir $d/seeds && \"$1\" write-cloud-corpus --domain 0 --out $d/seeds >/dev/null && \"$0\" -runs=200000 -max_len=4096 -seed=1 -artifact_prefix=$d/ $d $d/seeds; rc=$?; ls $d/crash-* 2>/dev/null && od -c $d/crash-* | head; rm -rf $d; exit $rc"
          ${cloud_fuzz} $<TARGET_FILE:dds_probe>)
set_tests_properties(CloudFuzz.TwoHundredThousandInputsWithoutACrash PROPERTIES LABELS unit TIMEOUT 180)

# Scenario files: any text through the scenario loader, seeded with the
# scenarios of config/scenarios/.
set(scenario_fuzz ${CMAKE_CURRENT_BINARY_DIR}/scenario_fuzz)
set(scenario_fuzz_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/scenario_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/sim/scenario.cpp
  ${PROJECT_SOURCE_DIR}/sim/world.cpp
  ${PROJECT_SOURCE_DIR}/sim/disturbances.cpp
  ${PROJECT_SOURCE_DIR}/shared/core/config_reader.cpp
  ${PROJECT_SOURCE_DIR}/shared/core/otter_model.cpp)
add_custom_command(
  OUTPUT ${scenario_fuzz}
  COMMAND ${TANDEM_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
          -fno-sanitize-recover=undefined -I${PROJECT_SOURCE_DIR} -isystem /usr/include/eigen3
          ${scenario_fuzz_sources} -lyaml-cpp -o ${scenario_fuzz}
  DEPENDS ${scenario_fuzz_sources}
  COMMENT "Building the scenario-file fuzz target with clang (libFuzzer, ASan, UBSan)"
  VERBATIM)
add_custom_target(scenario_fuzz ALL DEPENDS ${scenario_fuzz})
add_test(NAME ScenarioFuzz.TwentyThousandFilesWithoutACrash
  COMMAND sh -c "d=$(mktemp -d) && \"$0\" -runs=20000 -max_len=4096 -seed=1 -artifact_prefix=$d/ $d \"$1\"; rc=$?; ls $d/crash-* 2>/dev/null && head -c 2000 $d/crash-*; rm -rf $d; exit $rc"
          ${scenario_fuzz} ${PROJECT_SOURCE_DIR}/config/scenarios)
set_tests_properties(ScenarioFuzz.TwentyThousandFilesWithoutACrash PROPERTIES LABELS unit TIMEOUT 180)
