# libFuzzer targets for the input readers (docs/reliability.md): built alone
# with -DOCTOARM_FUZZ=ON and clang++, under AddressSanitizer and
# UndefinedBehaviorSanitizer; scripts/test runs each on its seed corpus
# (fuzz/corpus/<target>/) for a minute.
function(octoarm_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SRCS;LINK_LIBS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_link_libraries(${name} PRIVATE ${ARG_LINK_LIBS})
  target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

octoarm_add_fuzzer(scenario_fuzzer SRCS scenario_fuzzer.cc LINK_LIBS octoarm::io)
octoarm_add_fuzzer(session_fuzzer SRCS session_fuzzer.cc LINK_LIBS octoarm::io)
octoarm_add_fuzzer(markers_simple_fuzzer SRCS markers_fuzzer.cc LINK_LIBS octoarm::io
  DEFINITIONS OCTOARM_FUZZ_DEEPLABCUT=0)
octoarm_add_fuzzer(markers_dlc_fuzzer SRCS markers_fuzzer.cc LINK_LIBS octoarm::io
  DEFINITIONS OCTOARM_FUZZ_DEEPLABCUT=1)
octoarm_add_fuzzer(override_fuzzer SRCS override_fuzzer.cc ${PROJECT_SOURCE_DIR}/app/cli.cc
  LINK_LIBS octoarm::io octoarm::log CLI11::CLI11)
