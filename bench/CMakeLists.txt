# Google Benchmark programs; figures go in docs/benchmarks.md with the
# command that produced them. Not run by ctest: speed is measured, not tested.

function(octoarm_add_bench name)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc)
    add_executable(${name} ${name}.cc)
    target_link_libraries(${name} PRIVATE ${ARGN} benchmark::benchmark)
  endif()
endfunction()

octoarm_add_bench(simulation_bench octoarm::simulation octoarm::core)
if(TARGET octoarm_tracking)
  octoarm_add_bench(render_bench octoarm::tracking octoarm::core ${OpenCV_LIBS})
endif()
if(TARGET octoarm_reconstruction)
  octoarm_add_bench(reconstruction_bench octoarm::reconstruction octoarm::core)
endif()
if(TARGET octoarm_tracking)
  octoarm_add_bench(tracking_bench octoarm::tracking octoarm::core ${OpenCV_LIBS})
endif()
