# The fit: the scenario parameters that make the simulated arm move like a
# video's, an inverse problem over the simulation, which it reaches through
# the callback the app gives (fit.h). Ceres stays private (not in fit.h).
octoarm_add_library(NAME fit
  SRCS cost.cc evaluator.cc fit.cc scenario_from_video.cc search.cc uncertainty.cc
  PUBLIC_LINK_LIBS octoarm::compare octoarm::core octoarm::analysis
  PRIVATE_LINK_LIBS Ceres::ceres)

octoarm_add_test(NAME fit/cost_test SRCS cost_test.cc LINK_LIBS octoarm::fit)
octoarm_add_test(NAME fit/fit_test SRCS fit_test.cc LINK_LIBS octoarm::fit)
octoarm_add_test(NAME fit/scenario_from_video_test SRCS scenario_from_video_test.cc LINK_LIBS octoarm::fit)
