# The world: hull plant (and, later, UAV, camera and sensors). sim_node is its
# DDS adapter.
add_library(tandem_sim STATIC
  world.cpp
  scenario.cpp
  disturbances.cpp
  hull_plant.cpp
  uav_plant.cpp
  range_sensor.cpp
  camera_renderer.cpp
  simulation.cpp
  otter_emulator.cpp
  world_raster.cpp
  obstacle_oracle.cpp
)
target_link_libraries(tandem_sim PUBLIC tandem_core opencv_core opencv_imgproc Threads::Threads
                      PRIVATE tandem_warnings)

# The simulation's messages (what sim_node publishes), also used by benchmarks,
# and the emulation of PX4's DDS topics.
add_library(tandem_sim_dds STATIC sim_messages.cpp px4_emulator.cpp)
target_link_libraries(tandem_sim_dds PUBLIC tandem_sim tandem_dds PRIVATE tandem_warnings)

# The node's configuration (also the in-process runner's).
add_library(tandem_sim_config STATIC sim_node_config.cpp)
target_link_libraries(tandem_sim_config PUBLIC tandem_sim_dds PRIVATE tandem_warnings)

# The node itself (SimNode: its DDS entities and its loop), and its main.
add_library(tandem_sim_node STATIC sim_node.cpp)
target_link_libraries(tandem_sim_node PUBLIC tandem_sim_config PRIVATE tandem_warnings)

add_executable(sim_node sim_node_main.cpp)
target_link_libraries(sim_node PRIVATE tandem_sim_node tandem_warnings)
