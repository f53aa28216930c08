# The renderer of synthetic sessions (`octoarm synth`): a trajectory filmed
# into a session folder with ground truth, the video side's only source of
# truth. OpenCV is private: the public headers do not include it.
octoarm_add_library(NAME synth
  SRCS
    arm_pose.cc
    framing.cc
    frame_renderer.cc
    raster.cc
    render_io.cc
    renderer.cc
    texture.cc
  PUBLIC_LINK_LIBS octoarm::core octoarm::io
  PRIVATE_LINK_LIBS octoarm::analysis ${OCTOARM_OPENCV_LIBS})
# Out of the unity build's batches: `octoarm` links this library's other
# objects, and a batch holding these would load OpenCV into it.
set_source_files_properties(frame_renderer.cc raster.cc renderer.cc texture.cc PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

octoarm_add_test(NAME synth/renderer_test SRCS renderer_test.cc LINK_LIBS octoarm::synth ${OpenCV_LIBS})
octoarm_add_test(NAME synth/render_io_test SRCS render_io_test.cc LINK_LIBS octoarm::synth)
octoarm_add_test(NAME synth/scene_test SRCS scene_test.cc LINK_LIBS octoarm::synth ${OpenCV_LIBS})
