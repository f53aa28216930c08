# The compare stage: bend-speed profiles of video and simulation, bell fits,
# agreement metrics, and the fit of scenario parameters to a video.
octoarm_add_library(NAME compare
  SRCS compare.cc figures.cc fit.cc report.cc
  PUBLIC_LINK_LIBS octoarm::core octoarm::analysis
  PRIVATE_LINK_LIBS Ceres::ceres fmt::fmt)

octoarm_add_test(NAME compare/compare_test SRCS compare_test.cc LINK_LIBS octoarm::compare)
octoarm_add_test(NAME compare/fit_test SRCS fit_test.cc LINK_LIBS octoarm::compare)
