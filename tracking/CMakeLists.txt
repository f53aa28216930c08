# The video side. OpenCV is linked privately: the public headers of the
# stage (tracking/render/renderer.h) do not include it.
octoarm_add_library(NAME tracking
  SRCS
    render/arm_pose.cc
    render/frame_renderer.cc
    render/raster.cc
    render/renderer.cc
    render/texture.cc
  PUBLIC_LINK_LIBS octoarm::core
  PRIVATE_LINK_LIBS ${OpenCV_LIBS})

octoarm_add_test(NAME tracking/renderer_test SRCS render/renderer_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
