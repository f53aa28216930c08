# Fixture for the layering check: the fit linking the simulation.
octoarm_add_library(NAME fit
  SRCS search.cc
  PUBLIC_LINK_LIBS octoarm::compare octoarm::core
  PRIVATE_LINK_LIBS octoarm::simulation)
