# Google Benchmark programs; figures go in docs/benchmarks.md with the
# command that produced them. Not run by ctest: speed is measured, not tested.

function(octoarm_add_bench name)
  add_executable(${name} ${name}.cc)
  set_target_properties(${name} PROPERTIES UNITY_BUILD OFF)  # one source (as the tests, octoarm_add_test)
  target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark)
endfunction()

octoarm_add_bench(simulation_bench octoarm::simulation)
octoarm_add_bench(render_bench octoarm::synth ${OpenCV_LIBS})
octoarm_add_bench(reconstruction_bench octoarm::reconstruction octoarm::io octoarm::log)
octoarm_add_bench(tracking_bench octoarm::tracking octoarm::synth octoarm::io ${OpenCV_LIBS})
octoarm_add_bench(output_bench octoarm::simulation octoarm::io)
