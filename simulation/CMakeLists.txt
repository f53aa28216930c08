# The simulation stage: core types in, ArmTrajectory out; Eigen only.
octoarm_add_library(NAME simulation
  SRCS
    chain_solver.cc
    control.cc
    equilibrium.cc
    integrator.cc
    pursuit.cc
    rod_model.cc
    simulation.cc
    stability.cc
    step_control.cc
  PUBLIC_LINK_LIBS octoarm::core)

# One test executable per file: simulation/<name>.
foreach(test_name base_motion_test bend_shape_test cantilever_test cases_test chain_solver_test convergence_test divergence_test
                  equilibrium_test pursuit_test rod_model_test rod_terms_test settling_test stability_test step_control_test)
  octoarm_add_test(NAME simulation/${test_name} SRCS ${test_name}.cc LINK_LIBS octoarm::simulation octoarm::analysis)
endforeach()
# The limit-cycle study is in the `long` verification group (scripts/test
# runs it; the sanitizer pass leaves it out).
octoarm_add_test(NAME simulation/limit_cycle_long_test SRCS limit_cycle_long_test.cc LINK_LIBS octoarm::simulation
  LABELS long)
