# tandem_planning: the USV's path planner. Hybrid A* on a state lattice inside
# an OMPL planner, its motion model from the Otter hull model, and the path
# to initial trajectory step. See README.md here.
add_library(tandem_planning STATIC
  planner_config.cpp
  hull_turning.cpp
  path.cpp
  motion_primitives.cpp
  collision_checker.cpp
  traffic.cpp
  dubins_curve.cpp
  ompl_bridge.cpp
  nonholonomic_heuristic.cpp
  obstacle_heuristic.cpp
  search_cost.cpp
  analytic_expansion.cpp
  path_shortcutter.cpp
  hybrid_astar.cpp
  lattice_planner.cpp
  trajectory_builder.cpp
  path_planner.cpp
)
target_link_libraries(tandem_planning PUBLIC tandem_core tandem::ompl PRIVATE tandem_warnings)
