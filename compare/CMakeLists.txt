# The compare stage: bend-speed profiles of video and simulation, bell fits,
# agreement metrics.
octoarm_add_library(NAME compare
  SRCS compare.cc report.cc
  PUBLIC_LINK_LIBS octoarm::core octoarm::analysis
  PRIVATE_LINK_LIBS fmt::fmt)

octoarm_add_test(NAME compare/compare_test SRCS compare_test.cc LINK_LIBS octoarm::compare)
