# Fails when a stage folder reaches into another stage (STYLE.md rules 1-3).
# Data flows one way: core <- simulation; core <- tracking <- reconstruction
# <- compare; only app/ and tests/ may use several stages. A stage may
# include core/ and its own headers; its CMakeLists.txt may link only
# octoarm::core among the project's libraries.
#
# Usage: cmake -DROOT=<repository or fixture root> -P check_layering.cmake

cmake_minimum_required(VERSION 3.25)
set(stages simulation tracking reconstruction compare)
set(violations "")

foreach(folder core ${stages})
  if(NOT IS_DIRECTORY "${ROOT}/${folder}")
    continue()
  endif()
  file(GLOB_RECURSE sources "${ROOT}/${folder}/*.h" "${ROOT}/${folder}/*.cc")
  foreach(source ${sources})
    file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line ${includes})
      string(REGEX REPLACE "^[^\"]*\"([^/\"]+)/.*$" "\\1" included "${line}")
      if(included STREQUAL "${line}")
        continue()  # an include without a folder
      endif()
      if(included IN_LIST stages AND NOT included STREQUAL folder)
        file(RELATIVE_PATH shown "${ROOT}" "${source}")
        list(APPEND violations "${shown} includes ${included}/: ${line}")
      endif()
      if(included STREQUAL "app")
        file(RELATIVE_PATH shown "${ROOT}" "${source}")
        list(APPEND violations "${shown} includes app/: ${line}")
      endif()
    endforeach()
  endforeach()
  if(EXISTS "${ROOT}/${folder}/CMakeLists.txt")
    file(READ "${ROOT}/${folder}/CMakeLists.txt" listing)
    foreach(other ${stages})
      if(NOT other STREQUAL folder AND listing MATCHES "octoarm(::|_)${other}[^_a-z]")
        list(APPEND violations "${folder}/CMakeLists.txt links the ${other} stage")
      endif()
    endforeach()
  endif()
endforeach()

if(violations)
  list(JOIN violations "\n  " message)
  message(FATAL_ERROR "layering violations:\n  ${message}")
endif()
message(STATUS "layering: every stage depends on core only")
