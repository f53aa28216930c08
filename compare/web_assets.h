#pragma once
// The pages' scripts, compiled in at build time (compare/CMakeLists.txt,
// cmake/embed_files.cmake): Vega, Vega-Lite and vega-embed as npm ships them
// minified (versions in compare/web/package-lock.json), and report.js.

#include <string_view>
#include <vector>

namespace octoarm::compare {

struct WebAsset {
  std::string_view name;  // the file's name up to its first dot: "vega", "vega-lite", "vega-embed", "report".
  std::string_view text;
};

// In the order a page loads them.
const std::vector<WebAsset>& WebAssets();

}  // namespace octoarm::compare
