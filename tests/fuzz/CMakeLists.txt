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
          -fno-sanitize-recover=undefined -I${PROJECT_SOURCE_DIR} ${nmea_fuzz_sources} -o ${nmea_fuzz}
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
