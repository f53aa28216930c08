# The paper's scenarios, compiled in so `reproduce` runs from any folder.
set(paper_scenarios bend_formation bend_propagation obstacle hole moving_target target_at_infinity)
list(TRANSFORM paper_scenarios PREPEND ${PROJECT_SOURCE_DIR}/data/scenarios/ OUTPUT_VARIABLE paper_scenario_files)
list(TRANSFORM paper_scenario_files APPEND .json)
set(paper_scenarios_cc ${CMAKE_CURRENT_BINARY_DIR}/paper_scenarios.cc)
add_custom_command(OUTPUT ${paper_scenarios_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${paper_scenarios_cc} -DNAMESPACE=octoarm::app -DSYMBOL=PaperScenarios
          "-DFILES=${paper_scenario_files}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${paper_scenario_files} ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the paper's scenarios"
  VERBATIM)

# The `octoarm` executable: the command table and one file per command.
add_executable(octoarm
  ${paper_scenarios_cc}
  main.cc
  cli.cc
  compare_command.cc
  equilibrium_command.cc
  fit_command.cc
  fit_run.cc
  progress.cc
  pursuit_command.cc
  report_inputs.cc
  reproduce_command.cc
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
  octoarm::synth octoarm::io octoarm::analysis octoarm::log octoarm::core Ceres::ceres CLI11::CLI11 fmt::fmt
  ${OCTOARM_OPENCV_LIBS})
# SPEC.md: the binary is build/octoarm.
set_target_properties(octoarm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
