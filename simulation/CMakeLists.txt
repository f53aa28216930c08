# The simulation stage: core types in, ArmTrajectory out; Eigen only.
file(GLOB simulation_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER simulation_srcs EXCLUDE REGEX "_test\\.cc$")
if(NOT simulation_srcs)
  return()
endif()
octoarm_add_library(NAME simulation
  SRCS ${simulation_srcs}
  PUBLIC_LINK_LIBS octoarm::core)

# One test executable per *_test.cc: simulation/<name>.
file(GLOB simulation_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
foreach(test_src ${simulation_tests})
  get_filename_component(test_name ${test_src} NAME_WE)
  set(labels "")
  if(test_name MATCHES "_long_test$")
    set(labels long)
  endif()
  octoarm_add_test(NAME simulation/${test_name} SRCS ${test_src} LINK_LIBS octoarm::simulation LABELS ${labels})
endforeach()
