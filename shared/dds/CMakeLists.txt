# The DDS layer: participant profiles, QoS, typed RAII writers and readers,
# heartbeats and what every node's main shares. Algorithms never link this.
add_library(tandem_dds STATIC
  qos.cpp
  participant.cpp
  node_status.cpp
  node_runtime.cpp
  mission_clock.cpp
)
target_link_libraries(tandem_dds
  PUBLIC tandem_core tandem_msgs fastrtps fastcdr CLI11::CLI11 spdlog::spdlog
  PRIVATE tandem_warnings)
