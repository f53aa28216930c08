# Cross-stage tests: layering, the command line, tracking and the whole
# pipeline against synthetic ground truth.

add_test(NAME layering/every_library_stays_in_its_layer
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
# The check itself must catch each kind of violation in a fixture tree, and
# pass a stage's test that reads files and the fit on top of compare.
foreach(case
    "stage_including_another|tracking/tracker.cc includes simulation/"
    "renderer_including_a_stage|synth/renderer.cc includes tracking/"
    "vocabulary_including_a_file_format|core/trajectory.h includes core/io/"
    "stage_writing_files|compare/compare.cc includes core/io/"
    "stage_test_using_another_stage|simulation/cases_test.cc includes tracking/"
    "stage_linking_another_stage|reconstruction/CMakeLists.txt links tracking"
    "stage_library_linking_the_file_formats|the reconstruction library links the file formats"
    "stage_including_the_fit|compare/report.h includes fit/"
    "stage_linking_the_fit|compare/CMakeLists.txt links fit"
    "fit_including_the_simulation|fit/search.cc includes simulation/"
    "fit_linking_the_simulation|fit/CMakeLists.txt links simulation")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 expected)
  add_test(NAME layering/detects_a_${name}
    COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/testdata/layering_violation
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
  set_tests_properties(layering/detects_a_${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expected}")
endforeach()
add_test(NAME layering/allows_a_stage_test_to_read_files
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/testdata/layering_allowed
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)
add_test(NAME layering/allows_the_fit_to_build_on_compare
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/testdata/layering_allowed_fit
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.cmake)

octoarm_add_test(NAME tests/cli_test SRCS cli_test.cc LINK_LIBS octoarm::io)
target_compile_definitions(tests_cli_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
add_dependencies(tests_cli_test octoarm octoarm-video)
# The bad-input corpus: one test per folder of tests/bad_inputs/ (docs/reliability.md).
octoarm_add_test(NAME tests/bad_inputs_test SRCS bad_inputs_test.cc LINK_LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tests_bad_inputs_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>"
  OCTOARM_BAD_INPUTS="${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs" OCTOARM_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
add_dependencies(tests_bad_inputs_test octoarm octoarm-video)
# `octoarm run` killed at six points: nothing partial, the next run resumes (about 17 s).
octoarm_add_test(NAME tests/interrupt_test SRCS interrupt_test.cc LINK_LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tests_interrupt_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
add_dependencies(tests_interrupt_test octoarm octoarm-video)
octoarm_add_test(NAME tests/pipeline_test SRCS pipeline_test.cc
  LINK_LIBS octoarm::reconstruction octoarm::tracking octoarm::io octoarm::log ${OpenCV_LIBS})
# Each sample compared with the simulation it was filmed from, and with its truth (about 10 s).
octoarm_add_test(NAME tests/comparison_test SRCS comparison_test.cc LINK_LIBS octoarm::core nlohmann_json::nlohmann_json)
target_compile_definitions(tests_comparison_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
add_dependencies(tests_comparison_test octoarm octoarm-video)
# The compared profile against its truth at 25, 30 and 60 frames/s (about 20 s).
octoarm_add_test(NAME tests/compared_profile_test SRCS compared_profile_test.cc
  LINK_LIBS octoarm::core nlohmann_json::nlohmann_json LABELS long)
if(TARGET tests_compared_profile_test)  # not in the sanitizer tree (long)
  target_compile_definitions(tests_compared_profile_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
  add_dependencies(tests_compared_profile_test octoarm octoarm-video)
endif()
# Reconstruction over frames read back from a spool file, as the command reads them.
octoarm_add_test(NAME tests/reconstruction_stream_test SRCS reconstruction_stream_test.cc
  LINK_LIBS octoarm::reconstruction octoarm::io)
# Tracking against rendered ground truth: the renderer is the tracker's oracle.
octoarm_add_test(NAME tests/tracking_accuracy_test SRCS tracking_accuracy_test.cc
  LINK_LIBS octoarm::tracking octoarm::synth octoarm::io ${OpenCV_LIBS})
# The base decision on the end shapes users film, filmed, tracked and
# reconstructed against their truth (about 2 minutes).
octoarm_add_test(NAME tests/base_end_test SRCS base_end_test.cc
  LINK_LIBS octoarm::reconstruction octoarm::tracking octoarm::synth octoarm::io octoarm::log ${OpenCV_LIBS}
  LABELS long)
# Tracking without background or motion: still photographs and still clips,
# rendered (synth) and drawn, against their true centerlines.
octoarm_add_test(NAME tests/still_frame_test SRCS still_frame_test.cc
  LINK_LIBS octoarm::tracking octoarm::synth octoarm::io ${OpenCV_LIBS})
# `reproduce` end to end: every panel, its files, the figures' numbers (about 10 s).
octoarm_add_test(NAME tests/reproduce_test SRCS reproduce_test.cc LINK_LIBS nlohmann_json::nlohmann_json LABELS long)
if(TARGET tests_reproduce_test)  # not in the sanitizer tree (long)
  target_compile_definitions(tests_reproduce_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
  add_dependencies(tests_reproduce_test octoarm octoarm-video)
endif()
# The fit recovers the gain of the committed reaching sample, one search (about 6 s).
octoarm_add_test(NAME tests/fit_gain_test SRCS fit_gain_test.cc LINK_LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(tests_fit_gain_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
add_dependencies(tests_fit_gain_test octoarm octoarm-video)
# The fit recovers the gain and target a session was rendered with (about 2 minutes).
octoarm_add_test(NAME tests/fit_recovery_test SRCS fit_recovery_test.cc LINK_LIBS nlohmann_json::nlohmann_json LABELS long)
if(TARGET tests_fit_recovery_test)  # not in the sanitizer tree (long)
  target_compile_definitions(tests_fit_recovery_test PRIVATE OCTOARM_BINARY="$<TARGET_FILE:octoarm>")
  add_dependencies(tests_fit_recovery_test octoarm octoarm-video)
endif()

# The pages in headless Chromium, driven by puppeteer-core (compare/web's
# lockfile): plots drawn, nothing fetched, no error, the slider moves the
# frames; screenshots in build/tests/browser/ (about 20 s).
find_program(OCTOARM_NODE node)
find_program(OCTOARM_CHROMIUM NAMES chromium chromium-browser)
if(OCTOARM_NODE AND OCTOARM_CHROMIUM AND EXISTS ${PROJECT_SOURCE_DIR}/compare/web/node_modules/puppeteer-core)
  add_test(NAME browser/pages_work_offline_in_chromium
    COMMAND ${CMAKE_COMMAND} -DOCTOARM=$<TARGET_FILE:octoarm> -DNODE=${OCTOARM_NODE} -DCHROMIUM=${OCTOARM_CHROMIUM}
            -DWEB=${PROJECT_SOURCE_DIR}/compare/web -DWORK=${CMAKE_CURRENT_BINARY_DIR}/browser/pages
            -DSHOTS=${CMAKE_CURRENT_BINARY_DIR}/browser -P ${CMAKE_CURRENT_SOURCE_DIR}/browser/browser_test.cmake
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(browser/pages_work_offline_in_chromium PROPERTIES LABELS browser TIMEOUT 300)
else()
  message(WARNING "node, chromium or compare/web/node_modules missing: no browser test (run scripts/install-deps)")
endif()

# The Snakemake workflow against `octoarm run` on two sample sessions, a 2x2
# sweep, the rerun that has nothing to do and the Slurm profile's dry run
# (about a minute on 2 cores); skipped when snakemake is not installed.
add_test(NAME workflow/snakemake_writes_what_run_writes
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow/workflow_test.sh $<TARGET_FILE:octoarm> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/workflow)
set_tests_properties(workflow/snakemake_writes_what_run_writes PROPERTIES LABELS workflow SKIP_RETURN_CODE 77
  TIMEOUT 600)
