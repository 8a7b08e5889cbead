# The middleware-free core: configuration, time, the hull model. Everything
# else builds on it; it depends on nothing of the project.
add_library(tandem_core STATIC
  config_reader.cpp
  shutdown.cpp
  otter_model.cpp
  nmea.cpp
  geodesy.cpp
  occupancy_grid.cpp
  distance_field.cpp
  metrics.cpp
  pinhole.cpp
  rejection_counter.cpp
)
target_include_directories(tandem_core PUBLIC ${PROJECT_SOURCE_DIR})
# GeographicLib (geodesy.cpp) stays private: geodesy.hpp does not expose it.
target_link_libraries(tandem_core PUBLIC Eigen3::Eigen yaml-cpp
                      PRIVATE tandem::geographiclib tandem_warnings)
