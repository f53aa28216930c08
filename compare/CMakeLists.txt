# The compare stage: bend-speed profiles of video and simulation, bell fits,
# agreement metrics. Depends on core only.
octoarm_add_library(NAME compare
  SRCS compare.cc report.cc
  PUBLIC_LINK_LIBS octoarm::core)

octoarm_add_test(NAME compare/compare_test SRCS compare_test.cc LINK_LIBS octoarm::compare)
