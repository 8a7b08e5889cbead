# Benchmarks of the path planner.
#   planner_bench: the lattice planner against OMPL's RRT*, Informed RRT*,
#     BIT* and RRTConnect + simplification on every scenario (a table).
#   planning_microbench: distance field, heuristic, plan() (Google Benchmark).
add_executable(planner_bench planner_bench.cpp)
target_link_libraries(planner_bench PRIVATE tandem_planning tandem_sim tandem_warnings)
target_compile_definitions(planner_bench PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(planning_microbench planning_microbench.cpp)
target_link_libraries(planning_microbench PRIVATE tandem_planning tandem_sim benchmark::benchmark tandem_warnings)
target_compile_definitions(planning_microbench PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
