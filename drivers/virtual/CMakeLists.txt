# The virtual Kinect (SPEC §3.2): body, motion clips, BVH reader, depth renderer, SDK-like
# skeleton model. Links core, and the Kinect protocol library for the one disparity model.
add_library(tandem_virtual
  src/body.cpp
  src/bvh.cpp
  src/camera.cpp
  src/depth_renderer.cpp
  src/depth_pictures.cpp
  src/motion.cpp
  src/repetition_truth.cpp
  src/sdk_skeleton.cpp
  src/virtual_kinect.cpp
)
add_library(tandem::virtual ALIAS tandem_virtual)
target_include_directories(tandem_virtual PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(tandem_virtual PUBLIC tandem::core tandem::kinect)
tandem_warnings(tandem_virtual)
