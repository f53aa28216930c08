# The reconstruction stage: tracked frames in, ArmFrames and BendTrack
# out; Ceres stays private (not in reconstruction.h).
octoarm_add_library(NAME reconstruction
  SRCS
    bootstrap.cc
    bridging.cc
    chain_solver.cc
    reconstruction.cc
    smoother.cc
    temporal.cc
    weights.cc
    testing/accuracy.cc
    testing/synthetic_track.cc
  PUBLIC_LINK_LIBS octoarm::core octoarm::analysis
  PRIVATE_LINK_LIBS octoarm::log Ceres::ceres)

octoarm_add_test(NAME reconstruction/elastic_cost_test SRCS cost_functions/elastic_cost_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/smoothness_cost_test SRCS cost_functions/smoothness_cost_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/mark_position_cost_test SRCS cost_functions/mark_position_cost_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/centerline_distance_cost_test
  SRCS cost_functions/centerline_distance_cost_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/reconstruction_test SRCS reconstruction_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/bootstrap_test SRCS bootstrap_test.cc LINK_LIBS octoarm::reconstruction)
octoarm_add_test(NAME reconstruction/rod_prior_cost_test SRCS cost_functions/rod_prior_cost_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/smoother_test SRCS smoother_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/weights_test SRCS weights_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/temporal_test SRCS temporal_test.cc LINK_LIBS octoarm::reconstruction)
octoarm_add_test(NAME reconstruction/bridging_test SRCS bridging_test.cc LINK_LIBS octoarm::reconstruction)
octoarm_add_test(NAME reconstruction/chain_solver_test SRCS chain_solver_test.cc
  LINK_LIBS octoarm::reconstruction Ceres::ceres)
octoarm_add_test(NAME reconstruction/marks_test SRCS marks_test.cc LINK_LIBS octoarm::reconstruction)
