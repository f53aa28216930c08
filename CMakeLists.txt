cmake_minimum_required(VERSION 3.25)
project(octoarm VERSION 0.1.0 LANGUAGES CXX)

# Stages build in pipeline order; see README.md for the data flow.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OCTOARM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(OCTOARM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(OCTOARM_BUILD_BENCH "Build the Google Benchmark programs" ON)
# Only the input readers and their libFuzzer targets (fuzz/), with clang++.
option(OCTOARM_FUZZ "Build the libFuzzer targets of fuzz/ alone (needs CMAKE_CXX_COMPILER=clang++)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # A false positive of GCC 12 (its bug 105329): an overlapping memcpy in
  # `"literal" + std::string` once enough is inlined, as in the unity build.
  add_compile_options(-Wno-restrict)
endif()
if(OCTOARM_SANITIZE)
  # -O1, the level the sanitizers are meant to run at, and line tables
  # only (-g1), which is all their reports print: half the compile time of
  # -O2 -g on the Eigen, Ceres and nlohmann-json translation units. UBSan's
  # null and alignment checks, at every member access, double it again: a
  # null dereference is still reported (ASan's SEGV, with its stack), and a
  # misaligned access is harmless on x86-64.
  add_compile_options(-O1 -g1)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=null,alignment -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's 16-byte malloc alignment under ASan and then
  # frees with its own aligned scheme; matrices allocated inside the
  # (uninstrumented) Ceres library would be freed wrongly. Keep one scheme.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(tomlplusplus 3.3 REQUIRED)
if(OCTOARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "OCTOARM_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  set(OCTOARM_BUILD_TESTS OFF)
  include(cmake/octoarm_helpers.cmake)
  include_directories(${PROJECT_SOURCE_DIR})
  add_subdirectory(core)
  add_subdirectory(fuzz)
  return()
endif()
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs videoio ximgproc calib3d)
# What the libraries use; ximgproc (contrib) is only the reference thinning
# that a tracking test compares against, calib3d only the oracle of core's
# perspective camera test.
set(OCTOARM_OPENCV_LIBS opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
find_package(Ceres 2.1 REQUIRED)
if(OCTOARM_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
  include(GoogleTest)
  enable_testing()
endif()
if(OCTOARM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

include(cmake/octoarm_helpers.cmake)

# Includes are written from the repository root: "core/scenario.h".
include_directories(${PROJECT_SOURCE_DIR})

if(OCTOARM_BUILD_TESTS)
  # Shared test main: fixes the random seed before every test (COLMAP's gtest_main).
  add_library(octoarm_gtest_main STATIC tests/testing/gtest_main.cc)
  target_link_libraries(octoarm_gtest_main PUBLIC GTest::gtest)
endif()

foreach(dir core simulation tracking reconstruction compare fit synth app)
  add_subdirectory(${dir})
endforeach()
if(OCTOARM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(OCTOARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
