# The pages' plotting library (Vega, Vega-Lite, vega-embed, pinned by
# web/package-lock.json) and the pages' own script and style, compiled in so
# every page inlines them and opens offline.
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_files
  ${web}/node_modules/vega/build/vega.min.js
  ${web}/node_modules/vega-lite/build/vega-lite.min.js
  ${web}/node_modules/vega-embed/build/vega-embed.min.js
  ${web}/report.js)
foreach(file IN LISTS web_files)
  if(NOT EXISTS ${file})
    message(FATAL_ERROR "${file} is missing: run scripts/install-deps (npm ci in compare/web)")
  endif()
endforeach()
set(web_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc)
add_custom_command(OUTPUT ${web_assets_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${web_assets_cc} -DNAMESPACE=octoarm::compare -DSYMBOL=WebAssets
          -DHEADER=compare/web_assets.h -DTYPE=WebAsset -DESCAPE_URLS=ON
          "-DFILES=${web_files}" -P ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  DEPENDS ${web_files} ${web}/package-lock.json ${PROJECT_SOURCE_DIR}/cmake/embed_files.cmake
  COMMENT "Embedding the pages' plotting library"
  VERBATIM)

# The compare stage: bend-speed profiles of video and simulation, bell fits,
# agreement metrics, and the pages that show them.
octoarm_add_library(NAME compare
  SRCS compare.cc figures.cc report.cc vega.cc ${web_assets_cc}
  PUBLIC_LINK_LIBS octoarm::core octoarm::analysis
  PRIVATE_LINK_LIBS fmt::fmt nlohmann_json::nlohmann_json)

# The versions the page names, as the lockfile pins them.
file(READ ${web}/package-lock.json lock)
set(versions "")
foreach(package vega vega-lite vega-embed)
  string(JSON version GET "${lock}" packages "node_modules/${package}" version)
  list(APPEND versions "${package} ${version}")
endforeach()
list(JOIN versions ", " versions)
set_property(SOURCE vega.cc APPEND PROPERTY COMPILE_DEFINITIONS "OCTOARM_PLOT_LIBRARY_VERSIONS=\"${versions}\"")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${web}/package-lock.json)

octoarm_add_test(NAME compare/compare_test SRCS compare_test.cc LINK_LIBS octoarm::compare)
octoarm_add_test(NAME compare/metrics_test SRCS metrics_test.cc LINK_LIBS octoarm::compare)
octoarm_add_test(NAME compare/report_test SRCS report_test.cc LINK_LIBS octoarm::compare nlohmann_json::nlohmann_json)
