# The world: hull plant (and, later, UAV, camera and sensors). sim_node is its
# DDS adapter.
add_library(tandem_sim STATIC
  world.cpp
  scenario.cpp
  disturbances.cpp
  hull_plant.cpp
  uav_plant.cpp
  range_sensor.cpp
)
target_link_libraries(tandem_sim PUBLIC tandem_core PRIVATE tandem_warnings)

add_executable(sim_node sim_node_main.cpp sim_node_config.cpp)
target_link_libraries(sim_node PRIVATE tandem_sim tandem_dds tandem_warnings)
