# Fixture for the layering check: a stage linking the fit above it.
octoarm_add_library(NAME compare SRCS compare.cc PUBLIC_LINK_LIBS octoarm::core PRIVATE_LINK_LIBS octoarm::fit)
