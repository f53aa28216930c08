# The project's vocabulary: units, errors, the options check, the scenario,
# session, centerline and trajectory types, the camera model, statistics and
# polylines, the frame spool. Eigen only; what reads and writes files is core/io, the bend and
# low-pass analysis core/analysis, the logging wrapper core/log.
octoarm_add_library(NAME core
  SRCS
    camera.cc
    check.cc
    frame_spool.cc
    limits.cc
    polyline.cc
    scenario.cc
    statistics.cc
    trajectory.cc
    version.cc
  PUBLIC_LINK_LIBS Eigen3::Eigen)
target_compile_definitions(octoarm_core PRIVATE OCTOARM_VERSION="${PROJECT_VERSION}")

octoarm_add_test(NAME core/camera_test SRCS camera_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/statistics_test SRCS statistics_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/polyline_test SRCS polyline_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/frame_spool_test SRCS frame_spool_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/check_test SRCS check_test.cc LINK_LIBS octoarm::core)
octoarm_add_test(NAME core/trajectory_test SRCS trajectory_test.cc LINK_LIBS octoarm::core)

add_subdirectory(log)
add_subdirectory(analysis)
add_subdirectory(io)
