# The one logging wrapper; spdlog stays behind it.
octoarm_add_library(NAME log
  SRCS logging.cc
  PUBLIC_LINK_LIBS fmt::fmt
  PRIVATE_LINK_LIBS spdlog::spdlog)
