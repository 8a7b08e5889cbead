# Perception quality (segmentation, projection) and speed, end to end.
add_executable(perception_bench perception_bench.cpp)
target_link_libraries(perception_bench PRIVATE tandem_uav_dds tandem_sim_dds tandem_dataset tandem_warnings)
target_compile_definitions(perception_bench PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A gap between two walls: its width in the fused map against the true width, and the walls' recall.
add_executable(gap_study gap_study.cpp)
target_link_libraries(gap_study PRIVATE tandem_uav_dds tandem_sim_dds tandem_usv_config tandem_dataset tandem_warnings)
target_compile_definitions(gap_study PRIVATE TANDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
