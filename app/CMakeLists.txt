# The `octoarm` executable: the command table and one file per command.
add_executable(octoarm
  main.cc
  cli.cc
  compare_command.cc
  equilibrium_command.cc
  fit_command.cc
  fit_run.cc
  progress.cc
  pursuit_command.cc
  reconstruct_command.cc
  run_command.cc
  scenario_file.cc
  session_run.cc
  stage_files.cc
  simulate_command.cc
  simulation_run.cc
  stability_command.cc
  synth_command.cc
  track_command.cc
  validate_command.cc)
target_link_libraries(octoarm PRIVATE octoarm::simulation octoarm::tracking octoarm::reconstruction octoarm::compare
  octoarm::synth octoarm::io octoarm::analysis octoarm::log octoarm::core Ceres::ceres CLI11::CLI11 fmt::fmt)
# SPEC.md: the binary is build/octoarm.
set_target_properties(octoarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
