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

add_executable(sim_node sim_node_main.cpp sim_node_config.cpp sim_messages.cpp)
target_link_libraries(sim_node PRIVATE tandem_sim tandem_dds tandem_warnings)
