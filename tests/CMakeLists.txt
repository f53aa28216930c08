# Cross-stage tests: layering, the command line, and (as they land) the
# pipeline against synthetic ground truth.

add_test(NAME layering/stages_depend_on_core_only
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
# The check itself must catch a violation (a fixture tree with one).
add_test(NAME layering/detects_a_stage_including_another
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/testdata/layering_violation
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
set_tests_properties(layering/detects_a_stage_including_another PROPERTIES
  PASS_REGULAR_EXPRESSION "tracking/tracker.cc includes simulation/")

octoarm_add_test(NAME tests/cli_test SRCS cli_test.cc LINK_LIBS octoarm::core)
target_compile_definitions(tests_cli_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
add_dependencies(tests_cli_test octoarm)
octoarm_add_test(NAME tests/pipeline_test SRCS pipeline_test.cc LINK_LIBS octoarm::reconstruction octoarm::tracking octoarm::core ${OpenCV_LIBS})
