# tandem_control: the USV's trajectory tracking controllers (the paper's NMPC
# and its PID + line-of-sight baseline) and the reference generators their
# tests and benchmarks use.
add_library(tandem_control STATIC
  reference_sampler.cpp
  reference_generators.cpp
  current_estimator.cpp
  nmpc_tracker.cpp
  pid_los_tracker.cpp
)
target_link_libraries(tandem_control PUBLIC tandem_core tandem_planning NLopt::nlopt PRIVATE tandem_warnings)
