# Fixture for the layering check: a stage library linking the file formats and another stage.
octoarm_add_library(NAME reconstruction
  SRCS reconstruction.cc
  PUBLIC_LINK_LIBS octoarm::core octoarm::io
  PRIVATE_LINK_LIBS octoarm::tracking)
