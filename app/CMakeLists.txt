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

# Two executables from one command table (main.cc). `octoarm` holds the
# commands that need only the simulation (validate, simulate, equilibrium,
# stability, pursuit, reproduce, sweep, index) and links neither OpenCV nor Ceres, so it
# starts in milliseconds; it runs the video commands (synth, track,
# reconstruct, compare, fit, run) by executing `octoarm-video` beside it,
# which holds every command.
set(octoarm_simulation_sources
  ${paper_scenarios_cc}
  cli.cc
  equilibrium_command.cc
  index_command.cc
  progress.cc
  pursuit_command.cc
  reproduce_command.cc
  scenario_file.cc
  session_index.cc
  session_simulation.cc
  simulate_command.cc
  simulation_run.cc
  stability_command.cc
  stage_cache.cc
  stage_files.cc
  sweep_command.cc
  validate_command.cc)
set(octoarm_video_sources
  compare_command.cc
  fit_command.cc
  fit_run.cc
  reconstruct_command.cc
  report_inputs.cc
  run_command.cc
  session_run.cc
  synth_command.cc
  track_command.cc
  video_band.cc
  video_files.cc)

# Compiled once for both executables; only main.cc differs between them.
add_library(octoarm_simulation_commands OBJECT ${octoarm_simulation_sources})
target_link_libraries(octoarm_simulation_commands PUBLIC octoarm::simulation octoarm::compare octoarm::synth
  octoarm::io octoarm::analysis octoarm::log octoarm::core CLI11::CLI11 fmt::fmt)

add_executable(octoarm main.cc)
target_link_libraries(octoarm PRIVATE octoarm_simulation_commands)
# Libraries the simulation commands never call are not loaded at start-up.
target_link_options(octoarm PRIVATE -Wl,--as-needed)

add_executable(octoarm-video main.cc ${octoarm_video_sources})
target_compile_definitions(octoarm-video PRIVATE OCTOARM_VIDEO_COMMANDS=1)
target_link_libraries(octoarm-video PRIVATE octoarm_simulation_commands octoarm::tracking octoarm::reconstruction
  octoarm::fit Ceres::ceres ${OCTOARM_OPENCV_LIBS})
# SPEC.md: the binary is build/octoarm; octoarm-video sits beside it.
set_target_properties(octoarm octoarm-video PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# `octoarm` is not complete without the executable it hands video commands to.
add_dependencies(octoarm octoarm-video)
