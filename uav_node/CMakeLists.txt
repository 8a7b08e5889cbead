# The UAV: guidance and perception libraries, middleware-free, and uav_node,
# the executable that wires them to DDS.
add_subdirectory(perception)
add_library(tandem_uav STATIC
  overhead_guidance.cpp
)
target_link_libraries(tandem_uav PUBLIC tandem_core PRIVATE tandem_warnings)

# The perception's DDS side: CameraFrame in, ObstacleCloud out.
add_library(tandem_uav_dds STATIC camera_frame_source.cpp)
target_link_libraries(tandem_uav_dds PUBLIC tandem_perception tandem_dds PRIVATE tandem_warnings)

# The node's configuration (also the in-process runner's).
add_library(tandem_uav_config STATIC uav_node_config.cpp)
target_link_libraries(tandem_uav_config PUBLIC tandem_uav tandem_uav_dds PRIVATE tandem_warnings)

# The node: UavNode (uav_node.cpp, its readers and writers) and its main.
add_executable(uav_node uav_node_main.cpp uav_node.cpp)
target_link_libraries(uav_node PRIVATE tandem_uav_config tandem_warnings)
