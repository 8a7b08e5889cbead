# The message contract. Each .idl holds one message (plus the small types it
# owns); fastddsgen generates the C++ types and their serialisation into the
# build tree at build time. Nothing generated is ever committed.
set(TANDEM_IDL_FILES
  MessageHeader
  VesselState
  UavState
  CameraFrame
  ObstacleCloud
  ObstacleTracks
  RangeScan
  MissionGoal
  Trajectory
  ThrusterCommand
  UavSetpoint
  NodeStatus
  Clock
)
# PX4's own messages, as its uXRCE-DDS bridge puts them on DDS (px4_bridge and
# sim_node's PX4 emulation speak them).
set(TANDEM_PX4_IDL_FILES
  VehicleOdometry
  VehicleStatus
  TrajectorySetpoint
  OffboardControlMode
  VehicleCommand
)

set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/tandem_msgs)
file(MAKE_DIRECTORY ${gen_dir})
set(gen_sources)
foreach(name IN LISTS TANDEM_IDL_FILES)
  set(outputs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx
              ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN} -replace -I ${CMAKE_CURRENT_SOURCE_DIR} -d ${gen_dir}
            ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl ${CMAKE_CURRENT_SOURCE_DIR}/MessageHeader.idl
    WORKING_DIRECTORY ${gen_dir}
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()
foreach(name IN LISTS TANDEM_PX4_IDL_FILES)
  set(outputs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx
              ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/px4/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/px4/${name}.idl
    WORKING_DIRECTORY ${gen_dir}
    COMMENT "fastddsgen px4/${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()

add_library(tandem_msgs STATIC ${gen_sources})
# Generated headers include each other by bare name, hence both directories.
target_include_directories(tandem_msgs SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR} ${gen_dir})
target_link_libraries(tandem_msgs PUBLIC fastrtps fastcdr)
set_target_properties(tandem_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)
