# The project's vocabulary: units, errors, the options check, the scenario,
# session, centerline and trajectory types, the camera models (the planar view;
# the perspective camera and triangulation of multi-view 3D), statistics and
# polylines, the frame spool, the worker threads and the parallel loop over
# indices. Eigen and the threads library only; what reads and writes files is core/io, the bend and
# low-pass analysis core/analysis, the logging wrapper core/log.
find_package(Threads REQUIRED)

octoarm_add_library(NAME core
  SRCS
    camera.cc
    check.cc
    frame_spool.cc
    limits.cc
    perspective_camera.cc
    polyline.cc
    scenario.cc
    statistics.cc
    trajectory.cc
    version.cc
  PUBLIC_LINK_LIBS Eigen3::Eigen Threads::Threads)
target_compile_definitions(octoarm_core PRIVATE OCTOARM_VERSION="${PROJECT_VERSION}")

octoarm_add_test(NAME core/camera_test SRCS camera_test.cc LINK_LIBS octoarm::core)
# OpenCV (projectPoints, undistortPoints, Rodrigues) is the test's oracle; the library does not use it.
octoarm_add_test(NAME core/perspective_camera_test SRCS perspective_camera_test.cc
  LINK_LIBS octoarm::core opencv_core opencv_calib3d)
octoarm_add_test(NAME core/statistics_test SRCS statistics_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/polyline_test SRCS polyline_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/frame_spool_test SRCS frame_spool_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/check_test SRCS check_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/trajectory_test SRCS trajectory_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/parallel_test SRCS parallel_test.cc LINK_LIBS octoarm::core)

add_subdirectory(log)
add_subdirectory(analysis)
add_subdirectory(io)
