# Fails when a library reaches past its layer (STYLE.md rules 1-3).
#
#   core            vocabulary: types, units, errors, statistics, polylines
#   core/log        the logging wrapper
#   core/analysis   bend track, low-pass                       -> core
#   core/io         file formats                               -> core, core/analysis
#   simulation, tracking, reconstruction, compare (stages)     -> core, core/analysis, core/log
#   fit             the inverse problem over the simulation    -> core, core/analysis, core/log, compare
#   synth           the renderer of synthetic sessions         -> core, core/analysis, core/log, core/io
#   app/, tests/, bench/ may use everything.
#
# Nothing includes fit/ but app/, tests/, bench/ and the fit itself.
#
# A stage's or the fit's tests (*_test.cc) may also read files (core/io) and
# use the shared test helpers (tests/testing); they still may not use what
# their library may not. A CMakeLists.txt of core, a stage, the fit or synth
# links no stage, fit or synth that its sources may not include, and the
# library of a stage or of the fit does not link the file formats.
#
# Usage: cmake -DROOT=<repository or fixture root> -P check_layering.cmake

cmake_minimum_required(VERSION 3.25)
set(stages simulation tracking reconstruction compare)
set(allowed_core core)
set(allowed_core/log core core/log)
set(allowed_core/analysis core core/analysis)
set(allowed_core/io core core/analysis core/io)
foreach(stage ${stages})
  set(allowed_${stage} core core/analysis core/log ${stage})
endforeach()
set(allowed_fit core core/analysis core/log compare fit)
set(allowed_synth core core/analysis core/log core/io synth)
set(test_extras core/io tests)
set(layers core/log core/analysis core/io core ${stages} fit synth)
set(known_roots core ${stages} fit synth app tests bench)
set(violations "")

# The layer an include path ("core/io/x.h") or a source path belongs to.
function(layer_of path out)
  string(REGEX MATCH "^[^/]+/[^/]+/" two "${path}")
  foreach(sub log analysis io)
    if(two STREQUAL "core/${sub}/")
      set(${out} "core/${sub}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  string(REGEX REPLACE "/.*$" "" first "${path}")
  set(${out} "${first}" PARENT_SCOPE)
endfunction()

foreach(root_folder core synth ${stages} fit)
  if(NOT IS_DIRECTORY "${ROOT}/${root_folder}")
    continue()
  endif()
  file(GLOB_RECURSE sources "${ROOT}/${root_folder}/*.h" "${ROOT}/${root_folder}/*.cc")
  foreach(source ${sources})
    file(RELATIVE_PATH shown "${ROOT}" "${source}")
    layer_of("${shown}" layer)
    set(allowed ${allowed_${layer}})
    if(shown MATCHES "_test\\.cc$")
      list(APPEND allowed ${test_extras})
    endif()
    file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line ${includes})
      string(REGEX REPLACE "^[^\"]*\"([^\"]+)\".*$" "\\1" included "${line}")
      if(NOT included MATCHES "/")
        continue()  # an include without a folder
      endif()
      layer_of("${included}" target)
      if(NOT target IN_LIST known_roots AND NOT target IN_LIST layers)
        continue()  # not one of the project's folders
      endif()
      if(NOT target IN_LIST allowed)
        list(APPEND violations "${shown} includes ${target}/: ${line}")
      endif()
    endforeach()
  endforeach()
endforeach()

# Link lines: no library links a stage, the fit or synth that its layer may
# not include, and the library of a stage or of the fit does not link the
# file formats (their tests may).
foreach(folder core core/log core/analysis core/io synth ${stages} fit)
  if(NOT EXISTS "${ROOT}/${folder}/CMakeLists.txt")
    continue()
  endif()
  file(READ "${ROOT}/${folder}/CMakeLists.txt" listing)
  foreach(other ${stages} fit synth)
    if(NOT other IN_LIST allowed_${folder} AND NOT other STREQUAL folder
       AND listing MATCHES "octoarm(::|_)${other}[^_a-z]")
      list(APPEND violations "${folder}/CMakeLists.txt links ${other}")
    endif()
  endforeach()
  if(folder IN_LIST stages OR folder STREQUAL "fit")
    string(REGEX MATCHALL "octoarm_add_library\\([^)]*\\)" library_calls "${listing}")
    if(library_calls MATCHES "octoarm(::|_)io[^_a-z]")
      list(APPEND violations "${folder}/CMakeLists.txt: the ${folder} library links the file formats (octoarm::io)")
    endif()
  endif()
endforeach()

if(violations)
  list(JOIN violations "\n  " message)
  message(FATAL_ERROR "layering violations:\n  ${message}")
endif()
message(STATUS "layering: every library stays in its layer")
