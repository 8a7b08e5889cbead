#The multi - target tracker(measurements from clouds and scans, tracks, the
#GOSPA score) : middleware - free, on the core and Eigen only.
add_library(tandem_tracking STATIC assignment.cpp polygon.cpp measurements.cpp motion_filter.cpp tracker.cpp gospa.cpp)
    target_link_libraries(tandem_tracking PUBLIC tandem_core Eigen3::Eigen PRIVATE tandem_warnings)
