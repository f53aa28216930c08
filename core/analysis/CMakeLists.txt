# The bend track and the zero-phase low-pass: one implementation that the
# simulation side and the video side both call, so both are measured alike.
octoarm_add_library(NAME analysis
  SRCS bend.cc signal.cc
  PUBLIC_LINK_LIBS octoarm::core)

octoarm_add_test(NAME core/analysis/signal_test SRCS signal_test.cc LINK_LIBS octoarm::analysis)
octoarm_add_test(NAME core/analysis/bend_test SRCS bend_test.cc LINK_LIBS octoarm::analysis)
