# The UAV's perception (middleware-free): segmentation (the trained network
# through OpenCV's dnn, or the classical baseline), the paper's image
# expansion and clusters, pixels to world with depth or the water plane,
# the voxel grid, and the camera sources.
# The classical baseline's fitted parameters, built in (the fallback of the fallback).
set(classical_yaml ${PROJECT_SOURCE_DIR}/models/classical_segmenter.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${classical_yaml})
file(READ ${classical_yaml} CLASSICAL_YAML)
configure_file(classical_defaults.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/classical_defaults.cpp @ONLY)

add_library(tandem_perception STATIC
  frame.cpp
  segmenter.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/classical_defaults.cpp
  post_processing.cpp
  projection.cpp
  stereo_depth.cpp
  perception_pipeline.cpp
  camera_source.cpp
)
target_link_libraries(tandem_perception PUBLIC tandem_core ${OpenCV_LIBS} PRIVATE tandem_warnings)
