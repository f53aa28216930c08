# Fixture for the layering check: a stage's test may link the file formats.
octoarm_add_library(NAME compare SRCS compare.cc PUBLIC_LINK_LIBS octoarm::core octoarm::analysis)
octoarm_add_test(NAME compare/compare_test SRCS compare_test.cc LINK_LIBS octoarm::compare octoarm::io)
