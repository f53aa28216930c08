# Fixture for the layering check: the fit builds on compare, its tests may read files.
octoarm_add_library(NAME fit SRCS cost.cc PUBLIC_LINK_LIBS octoarm::compare octoarm::core octoarm::analysis)
octoarm_add_test(NAME fit/cost_test SRCS cost_test.cc LINK_LIBS octoarm::fit octoarm::io)
