# The UAV's perception (middleware-free): segmentation (the trained network
# through OpenCV's dnn, or the classical baseline), the seed's image
# expansion and clusters, pixels to world with depth or the water plane,
# the voxel grid, and the camera sources.
add_library(tandem_perception STATIC
  frame.cpp
  segmenter.cpp
  classical_defaults.cpp
  post_processing.cpp
  projection.cpp
  stereo_depth.cpp
  perception_pipeline.cpp
  camera_source.cpp
)
target_link_libraries(tandem_perception PUBLIC tandem_core ${OpenCV_LIBS} PRIVATE tandem_warnings)
