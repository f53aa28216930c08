# Project macros in the shape of COLMAP's CMakeHelper: each stage folder's
# CMakeLists.txt is then a short list of sources and dependencies.

# octoarm_add_library(NAME n SRCS ... [PUBLIC_LINK_LIBS ...] [PRIVATE_LINK_LIBS ...])
function(octoarm_add_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;PUBLIC_LINK_LIBS;PRIVATE_LINK_LIBS" ${ARGN})
  add_library(octoarm_${ARG_NAME} STATIC ${ARG_SRCS})
  add_library(octoarm::${ARG_NAME} ALIAS octoarm_${ARG_NAME})
  target_link_libraries(octoarm_${ARG_NAME}
    PUBLIC ${ARG_PUBLIC_LINK_LIBS} PRIVATE ${ARG_PRIVATE_LINK_LIBS})
endfunction()

# octoarm_add_test(NAME folder/x_test SRCS ... [LINK_LIBS ...] [LABELS ...])
# One ctest entry per TEST (gtest_discover_tests); LABELS marks long groups.
function(octoarm_add_test)
  if(NOT OCTOARM_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "NAME" "SRCS;LINK_LIBS;LABELS" ${ARGN})
  # The sanitizer tree runs the unit tests only (scripts/test): the long
  # verification runs in the release tree, and is not built here.
  if(OCTOARM_SANITIZE AND "long" IN_LIST ARG_LABELS)
    return()
  endif()
  string(REPLACE "/" "_" target ${ARG_NAME})
  add_executable(${target} ${ARG_SRCS})
  # File by file: a test has one to three sources, and a unity batch would
  # wrap them in a file that names the checkout's absolute path, which
  # ccache cannot share between clones.
  set_target_properties(${target} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(${target} PRIVATE ${ARG_LINK_LIBS} octoarm_gtest_main GTest::gtest GTest::gmock)
  set(props "")
  if(ARG_LABELS)
    set(props PROPERTIES LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${target}
    TEST_PREFIX "${ARG_NAME}/"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    DISCOVERY_TIMEOUT 60
    ${props})
endfunction()
