# optimiser_bench: the trajectory optimiser on every scenario's initial
# trajectory, exact adjoint gradients against the finite-difference and
# derivative-free NLopt paths (a table).
add_executable(optimiser_bench optimiser_bench.cpp)
target_link_libraries(optimiser_bench PRIVATE tandem_optimisation tandem_sim tandem_warnings)
target_compile_definitions(optimiser_bench PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
