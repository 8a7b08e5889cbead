# Benchmarks: each prints a table; docs/benchmarks.md quotes the figures with their commands.
# The DDS domain lock the tests take too (tests/support/domain_lease.hpp):
# tests/CMakeLists.txt defines it, here when the tests are not built.
if(NOT TARGET tandem_domain_lease)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/support ${CMAKE_CURRENT_BINARY_DIR}/domain_lease)
endif()
add_executable(dds_latency dds_latency.cpp)
target_link_libraries(dds_latency PRIVATE tandem_dds tandem_domain_lease tandem_warnings)

add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE tandem_sim benchmark::benchmark tandem_warnings)
target_compile_definitions(sim_bench PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE tandem_sim benchmark::benchmark tandem_warnings)

# The map's memory per km^2 of operating area (a table; no Google Benchmark).
add_executable(map_memory map_memory.cpp)
target_link_libraries(map_memory PRIVATE tandem_usv tandem_warnings)
add_executable(map_bench map_bench.cpp)
target_link_libraries(map_bench PRIVATE tandem_usv benchmark::benchmark tandem_warnings)

add_subdirectory(planning)
add_subdirectory(optimisation)
add_subdirectory(control)
add_subdirectory(perception)
add_subdirectory(tracking)
