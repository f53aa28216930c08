# The tracking stage: a session's video -> the arm's ordered centerline in
# every frame. OpenCV is linked privately: tracking/tracking.h does not
# include it.
find_package(Threads REQUIRED)

octoarm_add_library(NAME tracking
  SRCS
    video_source.cc
    background_model.cc
    colour_model.cc
    segmenter.cc
    skeleton.cc
    centerline_extractor.cc
    tracker.cc
    base_tracking.cc
    tip_filter.cc
    overlay.cc
  PUBLIC_LINK_LIBS octoarm::core
  PRIVATE_LINK_LIBS octoarm::log ${OCTOARM_OPENCV_LIBS} Threads::Threads)

octoarm_add_test(NAME tracking/video_source_test SRCS video_source_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/samples_test SRCS samples_test.cc LINK_LIBS octoarm::tracking octoarm::io ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/bad_input_test SRCS bad_input_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/skeleton_test SRCS skeleton_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/tip_filter_test SRCS tip_filter_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/segmenter_test SRCS segmenter_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/background_model_test SRCS background_model_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/base_tracking_test SRCS base_tracking_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/colour_model_test SRCS colour_model_test.cc LINK_LIBS octoarm::tracking ${OpenCV_LIBS})
octoarm_add_test(NAME tracking/ordered_parallel_map_test SRCS ordered_parallel_map_test.cc LINK_LIBS Threads::Threads)
