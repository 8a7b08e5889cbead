# Benchmarks: each prints a table; the README quotes the figures.
add_executable(dds_latency dds_latency.cpp)
target_link_libraries(dds_latency PRIVATE tandem_dds tandem_warnings)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE tandem_sim benchmark::benchmark tandem_warnings)
target_compile_definitions(sim_bench PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE tandem_sim benchmark::benchmark tandem_warnings)

add_executable(map_bench map_bench.cpp)
target_link_libraries(map_bench PRIVATE tandem_usv benchmark::benchmark tandem_warnings)

add_subdirectory(planning)
add_subdirectory(optimisation)
add_subdirectory(control)
add_subdirectory(perception)
