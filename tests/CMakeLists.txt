# The test suite: unit tests beside the code they test (mirroring the tree)
# and multi-process DDS tests. Every test is a ctest test (gtest_discover_tests).
include(GoogleTest)

# The DDS domain lock (tandem_domain_lease), shared with the benchmarks.
add_subdirectory(support)
add_library(tandem_test_support STATIC
  support/child_process.cpp
  support/dds_test_env.cpp
  support/temp_config.cpp
)
target_link_libraries(tandem_test_support PUBLIC tandem_dds tandem_domain_lease PRIVATE tandem_warnings)
# Whole missions as processes, for the fault tests.
add_library(tandem_mission_harness STATIC support/mission_harness.cpp)
target_link_libraries(tandem_mission_harness PUBLIC tandem_test_support tandem_report tandem_sim GTest::gtest
                      PRIVATE tandem_warnings)
target_compile_definitions(tandem_test_support PUBLIC
  TANDEM_BINARY_DIR="${PROJECT_BINARY_DIR}" TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# tandem_add_test(<name> SOURCES ... LIBS ... [DDS])
# DDS tests get a label, a time limit and the /dev/shm check after them.
function(tandem_add_test name)
  cmake_parse_arguments(arg "DDS" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} GTest::gtest_main tandem_warnings)
  target_compile_definitions(${name} PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(arg_DDS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30
      PROPERTIES LABELS "dds" TIMEOUT 90 FIXTURES_REQUIRED dds_shm)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS "unit" TIMEOUT 60)
  endif()
endfunction()

tandem_add_test(config_reader_test SOURCES shared/config_reader_test.cpp LIBS tandem_core)
tandem_add_test(otter_model_test SOURCES shared/otter_model_test.cpp LIBS tandem_core)
tandem_add_test(nmea_test SOURCES shared/nmea_test.cpp LIBS tandem_core)
tandem_add_test(geodesy_test SOURCES shared/geodesy_test.cpp LIBS tandem_core)
tandem_add_test(distance_field_test SOURCES shared/distance_field_test.cpp LIBS tandem_core)
tandem_add_test(metrics_test SOURCES shared/metrics_test.cpp LIBS tandem_core)
tandem_add_test(rejection_counter_test SOURCES shared/rejection_counter_test.cpp LIBS tandem_core)
tandem_add_test(stamp_check_test SOURCES shared/stamp_check_test.cpp LIBS tandem_core)
tandem_add_test(message_roundtrip_test SOURCES idl/message_roundtrip_test.cpp LIBS tandem_dds)
tandem_add_test(px4_messages_test SOURCES idl/px4_messages_test.cpp LIBS tandem_dds)
tandem_add_test(participant_qos_test SOURCES dds/participant_qos_test.cpp LIBS tandem_dds)
tandem_add_test(hull_plant_test SOURCES sim/hull_plant_test.cpp LIBS tandem_sim)
tandem_add_test(world_test SOURCES sim/world_test.cpp LIBS tandem_sim)
tandem_add_test(scenario_test SOURCES sim/scenario_test.cpp LIBS tandem_sim)
tandem_add_test(range_sensor_test SOURCES sim/range_sensor_test.cpp LIBS tandem_sim)
tandem_add_test(uav_plant_test SOURCES sim/uav_plant_test.cpp LIBS tandem_sim)
tandem_add_test(otter_emulator_test SOURCES sim/otter_emulator_test.cpp LIBS tandem_sim)
tandem_add_test(otter_link_test SOURCES bridges/otter_link_test.cpp LIBS tandem_otter_bridge tandem_sim)
# otter_bridge between DDS and sim_node's emulation of the Otter's interface.
tandem_add_test(otter_bridge_test DDS SOURCES nodes/otter_bridge_test.cpp LIBS tandem_test_support)
add_dependencies(otter_bridge_test sim_node otter_bridge dds_probe)
tandem_add_test(px4_offboard_test SOURCES bridges/px4_offboard_test.cpp LIBS tandem_px4_bridge)
tandem_add_test(px4_emulator_test SOURCES sim/px4_emulator_test.cpp LIBS tandem_sim_dds)
# px4_bridge between Tandem's UAV topics and sim_node's emulation of PX4's.
tandem_add_test(px4_bridge_test DDS SOURCES nodes/px4_bridge_test.cpp LIBS tandem_test_support)
add_dependencies(px4_bridge_test sim_node px4_bridge dds_probe)
# usv_node against bad clouds and goals.
tandem_add_test(bad_input_test DDS SOURCES nodes/bad_input_test.cpp LIBS tandem_test_support)
add_dependencies(bad_input_test usv_node dds_probe)
# The goal rules between processes: newest goal wins, a cancel survives a restart.
tandem_add_test(goal_contract_test DDS SOURCES nodes/goal_contract_test.cpp LIBS tandem_test_support)
add_dependencies(goal_contract_test sim_node usv_node dds_probe)
# DDS Security: outsiders locked out, permissions by role.
tandem_add_test(security_test DDS SOURCES nodes/security_test.cpp LIBS tandem_test_support)
add_dependencies(security_test sim_node dds_probe)
tandem_add_test(camera_renderer_test SOURCES sim/camera_renderer_test.cpp LIBS tandem_sim)
tandem_add_test(simulation_test SOURCES sim/simulation_test.cpp LIBS tandem_sim)
tandem_add_test(obstacle_oracle_test SOURCES sim/obstacle_oracle_test.cpp LIBS tandem_sim)
tandem_add_test(goal_seeking_controller_test SOURCES usv_node/goal_seeking_controller_test.cpp LIBS tandem_usv)
tandem_add_test(map_fusion_test SOURCES usv_node/map_fusion_test.cpp LIBS tandem_usv)
tandem_add_test(path_follower_test SOURCES usv_node/path_follower_test.cpp LIBS tandem_usv)
tandem_add_test(input_validation_test SOURCES usv_node/input_validation_test.cpp LIBS tandem_usv)
tandem_add_test(planning_worker_test SOURCES usv_node/planning_worker_test.cpp LIBS tandem_usv tandem_sim)
tandem_add_test(goal_rules_test SOURCES usv_node/goal_rules_test.cpp LIBS tandem_usv_config)
tandem_add_test(geofence_test SOURCES usv_node/geofence_test.cpp LIBS tandem_usv)
tandem_add_test(moving_obstacles_test SOURCES usv_node/moving_obstacles_test.cpp LIBS tandem_usv tandem_sim)
tandem_add_test(overhead_guidance_test SOURCES uav_node/overhead_guidance_test.cpp LIBS tandem_uav)

add_subdirectory(usv_node/planning)
add_subdirectory(usv_node/optimisation)
add_subdirectory(usv_node/control)
add_subdirectory(tracking)
# libFuzzer targets (clang), run briefly.
add_subdirectory(fuzz)
add_subdirectory(interop)

# Multi-process DDS tests: dds_probe is the far end of each.
add_executable(dds_probe dds/dds_probe.cpp dds/probe_messages.cpp)
target_link_libraries(dds_probe PRIVATE tandem_dds tandem_sim tandem_warnings)
set_target_properties(dds_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
tandem_add_test(dds_discovery_test DDS SOURCES dds/dds_discovery_test.cpp LIBS tandem_test_support)
add_dependencies(dds_discovery_test dds_probe)
tandem_add_test(node_processes_test DDS SOURCES nodes/node_processes_test.cpp LIBS tandem_test_support)
add_dependencies(node_processes_test sim_node uav_node usv_node dds_probe)
tandem_add_test(sim_node_test DDS SOURCES nodes/sim_node_test.cpp LIBS tandem_test_support)
add_dependencies(sim_node_test sim_node usv_node dds_probe)

add_executable(shm_leftovers_test dds/shm_leftovers_test.cpp)
target_link_libraries(shm_leftovers_test PRIVATE tandem_test_support GTest::gtest_main tandem_warnings)
add_test(NAME shm_leftovers COMMAND shm_leftovers_test)
set_tests_properties(shm_leftovers PROPERTIES LABELS "dds" FIXTURES_CLEANUP dds_shm TIMEOUT 30)

# The UAV's perception (uav_node/perception, uav_node/camera_frame_source).
tandem_add_test(perception_test SOURCES uav_node/perception/perception_test.cpp
                LIBS tandem_uav_dds tandem_sim_dds tandem_dataset)
# A gap between two walls stays open in the USV's map built from the UAV's camera.
tandem_add_test(gap_test SOURCES uav_node/perception/gap_test.cpp
                LIBS tandem_uav_dds tandem_sim_dds tandem_usv_config tandem_dataset)

# A mission's record and report (tools/mission_log, tools/mission_report).
tandem_add_test(mission_report_test SOURCES tools/mission_report_test.cpp LIBS tandem_report)
# The experiments' comparison figures (tools/experiment_figures).
tandem_add_test(experiment_figures_test SOURCES tools/experiment_figures_test.cpp LIBS tandem_report)

# usv_node's mission state machine (usv_node/mission_controller).
tandem_add_test(mission_controller_test SOURCES usv_node/mission_controller_test.cpp LIBS tandem_usv)

# Whole missions: the three nodes over DDS (slow), compared with the in-process runner.
add_executable(mission_test nodes/mission_test.cpp)
target_link_libraries(mission_test PRIVATE tandem_test_support tandem_runner GTest::gtest_main tandem_warnings)
target_compile_definitions(mission_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(mission_test sim_node uav_node usv_node recorder otter_bridge px4_bridge)
# Faults during whole missions (nodes killed and restarted).
add_executable(fault_test nodes/fault_test.cpp nodes/secure_mission_test.cpp)
target_link_libraries(fault_test PRIVATE tandem_mission_harness GTest::gtest_main tandem_warnings)
target_compile_definitions(fault_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(fault_test sim_node uav_node usv_node recorder)
gtest_discover_tests(fault_test DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS faults TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED dds_shm)
# Missions over a lossy network, each inside a network namespace of its own
# with nothing but loopback (the lossy transport cannot be bound to
# 127.0.0.1; unshare needs root, as CI runs).
add_executable(network_fault_test nodes/network_fault_test.cpp)
target_link_libraries(network_fault_test PRIVATE tandem_mission_harness GTest::gtest_main tandem_warnings)
target_compile_definitions(network_fault_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(network_fault_test sim_node uav_node usv_node recorder)
foreach(case Loss/NetworkFaults.TheMissionCompletesWhenThisShareOfTheVehiclesDatagramsIsLost/20Percent
             Loss/NetworkFaults.TheMissionCompletesWhenThisShareOfTheVehiclesDatagramsIsLost/30Percent
             NetworkPartition.ATwoSecondPartitionMidMissionDelaysButDoesNotStopTheMission)
  add_test(NAME ${case}
    COMMAND unshare -n sh -c "ip link set lo up && exec \"$0\" --gtest_filter=\"$1\"" $<TARGET_FILE:network_fault_test> ${case})
  set_tests_properties(${case} PROPERTIES LABELS faults TIMEOUT 300 RUN_SERIAL TRUE FIXTURES_REQUIRED dds_shm)
endforeach()
# Soak: a long mission loop in lockstep (2 simulated minutes here;
# TANDEM_SOAK_SIM_MIN=30 build/tests/soak_test for the long run).
add_executable(soak_test nodes/soak_test.cpp)
target_link_libraries(soak_test PRIVATE tandem_mission_harness GTest::gtest_main tandem_warnings)
target_compile_definitions(soak_test PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(soak_test sim_node uav_node usv_node recorder)
gtest_discover_tests(soak_test DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS soak TIMEOUT 600 RUN_SERIAL TRUE FIXTURES_REQUIRED dds_shm)
# One at a time: a mission's asynchronous parts (perception, planning) are
# sensitive to how busy the two cores are.
gtest_discover_tests(mission_test DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS slow TIMEOUT 480 RUN_SERIAL TRUE FIXTURES_REQUIRED dds_shm)

# The experiment runner (tools/experiments): determinism and the paper's ordering.
tandem_add_test(experiments_test SOURCES tools/experiments_test.cpp LIBS tandem_experiments)
# A goal's cruise speed, planned and sailed (a whole mission in one process, tools/mission_runner).
tandem_add_test(mission_runner_test SOURCES tools/mission_runner_test.cpp LIBS tandem_runner)
# A mission's outcome (collided, arrived, aborted, timed out) on synthetic records, in every report.
tandem_add_test(mission_outcome_test SOURCES tools/mission_outcome_test.cpp LIBS tandem_experiments)
# Encounters with other vessels scored by the rules of the road, on synthetic records.
tandem_add_test(encounter_scores_test SOURCES tools/encounter_scores_test.cpp LIBS tandem_encounters)

# The dependency rules (the table in tools/check_dependencies.cmake) over every
# #include of the tree; and the check failing, as it must, on a small tree
# that breaks them on purpose (tools/dependency_fixture/README.md).
set(check_dependencies ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_dependencies.cmake)
add_test(NAME Dependencies.IncludesFollowTheWrittenDirection
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${check_dependencies})
add_test(NAME Dependencies.TheCheckFailsOnABrokenRule
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/tools/dependency_fixture -P ${check_dependencies})
set_tests_properties(Dependencies.IncludesFollowTheWrittenDirection Dependencies.TheCheckFailsOnABrokenRule
  PROPERTIES LABELS unit TIMEOUT 60)
# Passes only on the core's include of the DDS layer, named by file, line and
# rule, followed by the failure's count of all six problems.
set_tests_properties(Dependencies.TheCheckFailsOnABrokenRule PROPERTIES PASS_REGULAR_EXPRESSION
  "shared/core/wrong_way[.]hpp:5: #include \"shared/dds/participant[.]hpp\": includes dds [^\n]*; rule 'core' [^\n]* may include only: core\n.*check_dependencies: 6 problems in 11 files")

# The layout of every C++ source (.clang-format at the top), and the check
# failing, as it must, on a file laid out otherwise (written here, in the
# build tree, with the project's .clang-format beside it).
set(check_format ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_format.cmake)
set(format_fixture ${CMAKE_CURRENT_BINARY_DIR}/format_fixture)
file(WRITE ${format_fixture}/squeezed.cpp "int   main( ){return 0;}\n")
configure_file(${PROJECT_SOURCE_DIR}/.clang-format ${format_fixture}/.clang-format COPYONLY)
add_test(NAME Format.SourcesFollowClangFormat COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${check_format})
add_test(NAME Format.TheCheckFailsOnAFileLaidOutOtherwise
  COMMAND ${CMAKE_COMMAND} -DROOT=${format_fixture} -P ${check_format})
set_tests_properties(Format.SourcesFollowClangFormat Format.TheCheckFailsOnAFileLaidOutOtherwise
  PROPERTIES LABELS unit TIMEOUT 120)
set_tests_properties(Format.TheCheckFailsOnAFileLaidOutOtherwise PROPERTIES PASS_REGULAR_EXPRESSION
  "check_format: differs: squeezed[.]cpp.*check_format: 1 of 1 files differ from [.]clang-format")

# The QoS contract as a client outside Tandem meets it (durations, incompatible
# peers, camera frames over UDP alone). Its own main: it is also the camera
# writer process of its camera tests.
add_executable(qos_contract_test dds/qos_contract_test.cpp)
target_link_libraries(qos_contract_test PRIVATE tandem_test_support GTest::gtest tandem_warnings)
gtest_discover_tests(qos_contract_test DISCOVERY_TIMEOUT 30
  PROPERTIES LABELS "dds" TIMEOUT 90 FIXTURES_REQUIRED dds_shm)
