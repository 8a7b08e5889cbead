# The USV: guidance and control libraries (middleware-free) and usv_node, the
# executable that wires them to DDS.
# Path planning: the lattice / Hybrid A* planner inside OMPL (target tandem_planning).
add_subdirectory(planning)
# Trajectory optimisation against the hull dynamics (target tandem_optimisation).
add_subdirectory(optimisation)
# Trajectory tracking: NMPC and the PID baseline (target tandem_control).
add_subdirectory(control)

add_library(tandem_usv STATIC
  goal_seeking_controller.cpp
  map_fusion.cpp
  path_follower.cpp
  planning_worker.cpp
  mission_controller.cpp
  input_validation.cpp
  goal_arbiter.cpp
)
target_link_libraries(tandem_usv PUBLIC tandem_core tandem_tracking tandem_planning tandem_optimisation tandem_control
  Threads::Threads
  PRIVATE spdlog::spdlog tandem_warnings)

# The node's configuration and its message conversions (also the in-process runner's).
add_library(tandem_usv_config STATIC usv_node_config.cpp usv_messages.cpp state_file.cpp)
target_link_libraries(tandem_usv_config PUBLIC tandem_usv tandem_dds PRIVATE tandem_warnings)

add_executable(usv_node usv_node_main.cpp usv_node.cpp)
target_link_libraries(usv_node PRIVATE tandem_usv_config tandem_warnings)
