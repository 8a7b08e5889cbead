# NMPC solve-time distribution and tracking against a converged solve.
add_executable(nmpc_bench nmpc_bench.cpp)
target_link_libraries(nmpc_bench PRIVATE tandem_control tandem_sim tandem_warnings)

# How the PID baseline's default gains were chosen (grid search).
add_executable(pid_tuning pid_tuning.cpp)
target_link_libraries(pid_tuning PRIVATE tandem_control tandem_optimisation tandem_sim tandem_warnings)
target_compile_definitions(pid_tuning PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
