# NMPC solve-time distribution and tracking against a converged solve.
add_executable(nmpc_bench nmpc_bench.cpp)
target_link_libraries(nmpc_bench PRIVATE tandem_control tandem_sim tandem_warnings)
