# Interoperability: the contract (idl/) read by another DDS vendor's tools,
# and a Cyclone DDS client talking to Tandem's nodes (docs/cyclone_dds.md).
find_package(CycloneDDS REQUIRED)  # Debian: cyclonedds-dev, cyclonedds-tools (scripts/install_deps.sh)
find_program(IDLC idlc REQUIRED)

# Every IDL file of the contract compiles with fastddsgen and with Cyclone's
# idlc without a warning; and each check fails, as it must, on the fixture
# (idl_fixture/: a struct without extensibility, an unknown annotation).
set(check_idl ${CMAKE_CURRENT_SOURCE_DIR}/check_idl.cmake)
set(idl_scratch ${CMAKE_CURRENT_BINARY_DIR}/idl_check)
set(idl_fixture ${CMAKE_CURRENT_SOURCE_DIR}/idl_fixture)
add_test(NAME Idl.CompilesWithFastddsgenWithoutWarnings
  COMMAND ${CMAKE_COMMAND} -DTOOL=fastddsgen -DPROGRAM=${FASTDDSGEN} -DIDL_DIR=${PROJECT_SOURCE_DIR}/idl
          -DWORK_DIR=${idl_scratch}/contract -P ${check_idl})
add_test(NAME Idl.CompilesWithIdlcWithoutWarnings
  COMMAND ${CMAKE_COMMAND} -DTOOL=idlc -DPROGRAM=${IDLC} -DIDL_DIR=${PROJECT_SOURCE_DIR}/idl
          -DWORK_DIR=${idl_scratch}/contract -P ${check_idl})
add_test(NAME Idl.TheFastddsgenCheckFailsOnAWarning
  COMMAND ${CMAKE_COMMAND} -DTOOL=fastddsgen -DPROGRAM=${FASTDDSGEN} -DIDL_DIR=${idl_fixture}
          -DWORK_DIR=${idl_scratch}/fixture -P ${check_idl})
add_test(NAME Idl.TheIdlcCheckFailsOnAWarning
  COMMAND ${CMAKE_COMMAND} -DTOOL=idlc -DPROGRAM=${IDLC} -DIDL_DIR=${idl_fixture}
          -DWORK_DIR=${idl_scratch}/fixture -P ${check_idl})
set_tests_properties(Idl.CompilesWithFastddsgenWithoutWarnings Idl.CompilesWithIdlcWithoutWarnings
                     Idl.TheFastddsgenCheckFailsOnAWarning Idl.TheIdlcCheckFailsOnAWarning
  PROPERTIES LABELS unit TIMEOUT 120)
# Each passes only on its fixture's own finding, then the failure's count:
# fastddsgen warns of the unknown annotation only; idlc of both files.
set_tests_properties(Idl.TheFastddsgenCheckFailsOnAWarning PROPERTIES PASS_REGULAR_EXPRESSION
  "check_idl: fastddsgen: UnknownAnnotation[.]idl: WARNING [(]File UnknownAnnotation, Line [0-9]+[)]: Annotation not_an_annotation not supported[^\n]*\ncheck_idl: fastddsgen: 1 of 2 files of [^\n]* print warnings or errors")
set_tests_properties(Idl.TheIdlcCheckFailsOnAWarning PROPERTIES PASS_REGULAR_EXPRESSION
  "check_idl: idlc: Unannotated[.]idl: No default extensibility provided[^\n]*\ncheck_idl: idlc: UnknownAnnotation[.]idl: [^\n]*Unrecognized annotation: @not_an_annotation\ncheck_idl: idlc: 2 of 2 files of [^\n]* print warnings or errors")

# The Cyclone DDS client, on types idlc generates at build time from the same
# IDL files (C, into the build tree; nothing generated is committed).
enable_language(C)
set(cyclone_idl MessageHeader VesselState Trajectory NodeStatus MissionGoal)
set(cyclone_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone_msgs)
file(MAKE_DIRECTORY ${cyclone_gen})
set(cyclone_sources)
foreach(name IN LISTS cyclone_idl)
  add_custom_command(
    OUTPUT ${cyclone_gen}/${name}.c ${cyclone_gen}/${name}.h
    COMMAND ${IDLC} -I ${PROJECT_SOURCE_DIR}/idl -o ${cyclone_gen} ${PROJECT_SOURCE_DIR}/idl/${name}.idl
    DEPENDS ${PROJECT_SOURCE_DIR}/idl/${name}.idl ${PROJECT_SOURCE_DIR}/idl/MessageHeader.idl
    WORKING_DIRECTORY ${cyclone_gen}
    COMMENT "idlc ${name}.idl"
    VERBATIM)
  list(APPEND cyclone_sources ${cyclone_gen}/${name}.c)
endforeach()
add_library(tandem_cyclone_msgs STATIC ${cyclone_sources})
target_include_directories(tandem_cyclone_msgs SYSTEM PUBLIC ${cyclone_gen})
target_link_libraries(tandem_cyclone_msgs PUBLIC CycloneDDS::ddsc)

add_executable(cyclone_client cyclone_client.cpp)
target_link_libraries(cyclone_client PRIVATE tandem_cyclone_msgs tandem_warnings)
# Its one piece of the project: shared/core/network_namespace.hpp (header only).
target_include_directories(cyclone_client PRIVATE ${PROJECT_SOURCE_DIR})
set_target_properties(cyclone_client PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests/interop)

# The client and the three nodes on one domain, inside a network namespace
# with nothing but loopback (Cyclone 0.10 binds 0.0.0.0; unshare needs root,
# as CI runs).
add_executable(interop_test interop_test.cpp)
target_link_libraries(interop_test PRIVATE tandem_test_support GTest::gtest_main tandem_warnings)
target_compile_definitions(interop_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(interop_test cyclone_client sim_node uav_node usv_node)
set(case Interop.CycloneClientExchangesDataWithTandemNodes)
add_test(NAME ${case}
  COMMAND unshare -n sh -c "ip link set lo up && exec \"$0\" --gtest_filter=\"$1\"" $<TARGET_FILE:interop_test> ${case})
set_tests_properties(${case} PROPERTIES LABELS "dds;interop" TIMEOUT 180 RUN_SERIAL TRUE FIXTURES_REQUIRED dds_shm)
