# The video side: tracking (video -> ordered centerlines) and the synthetic
# renderer that is its inverse (tracking/render/). OpenCV is linked
# privately: the public headers (tracking/tracking.h,
# tracking/render/renderer.h) do not include it.
find_package(Threads REQUIRED)

octoarm_add_library(NAME tracking
  SRCS
    video_source.cc
    segmenter.cc
    skeleton.cc
    centerline_extractor.cc
    tracker.cc
    tip_filter.cc
    overlay.cc
    render/arm_pose.cc
    render/frame_renderer.cc
    render/raster.cc
    render/renderer.cc
    render/texture.cc
  PUBLIC_LINK_LIBS octoarm::core
  PRIVATE_LINK_LIBS ${OpenCV_LIBS} Threads::Threads)

octoarm_add_test(NAME tracking/renderer_test SRCS render/renderer_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/video_source_test SRCS video_source_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/tracking_accuracy_test SRCS tracking_accuracy_test.cc
  LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/samples_test SRCS samples_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/bad_input_test SRCS bad_input_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/skeleton_test SRCS skeleton_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/tip_filter_test SRCS tip_filter_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/segmenter_test SRCS segmenter_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/ordered_parallel_map_test SRCS ordered_parallel_map_test.cc LINK_LIBS Threads::Threads)
