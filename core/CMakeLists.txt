octoarm_add_library(NAME core
  SRCS
    scenario.cc
    trajectory.cc
  PUBLIC_LINK_LIBS Eigen3::Eigen)
