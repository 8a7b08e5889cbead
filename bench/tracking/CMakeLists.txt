# The tracker: its update time per cloud, and its scores on the scenario runs.
add_executable(tracker_bench tracker_bench.cpp)
target_link_libraries(tracker_bench PRIVATE tandem_tracking tandem_sim tandem_warnings)
add_executable(tracking_scores tracking_scores.cpp)
target_link_libraries(tracking_scores PRIVATE tandem_tracking tandem_sim tandem_runner tandem_warnings)
target_compile_definitions(tracking_scores PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
