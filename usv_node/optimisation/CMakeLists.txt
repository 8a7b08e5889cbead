# tandem_optimisation: the paper's global trajectory optimisation (GOP) of the
# planner's initial trajectory against the Otter hull dynamics, with NLopt.
add_library(tandem_optimisation STATIC
  trajectory_optimiser.cpp
)
target_link_libraries(tandem_optimisation PUBLIC tandem_core tandem_planning NLopt::nlopt PRIVATE tandem_warnings)
