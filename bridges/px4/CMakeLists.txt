# The PX4 bridge: its middleware-free core (PX4's messages to and from
# Tandem's frames and clock, the offboard supervisor), and the executable that
# puts it between Tandem's UAV topics and PX4's.
add_library(tandem_px4_bridge STATIC px4_offboard.cpp px4_bridge_config.cpp)
target_link_libraries(tandem_px4_bridge PUBLIC tandem_msgs tandem_dds Eigen3::Eigen PRIVATE tandem_warnings)

add_executable(px4_bridge px4_bridge_main.cpp)
target_link_libraries(px4_bridge PRIVATE tandem_px4_bridge tandem_dds spdlog::spdlog tandem_warnings)
