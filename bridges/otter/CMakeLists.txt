# The Otter bridge's middleware-free core: the TCP link to the Otter's
# on-board system (otter_link). The DDS executable will link it.
add_library(tandem_otter_bridge STATIC otter_link.cpp)
target_link_libraries(tandem_otter_bridge PUBLIC tandem_core PRIVATE tandem_warnings)
