#pragma once
// Files compiled into the binary at build time (cmake/embed_files.cmake).

#include <string_view>
#include <vector>

namespace octoarm::app {

struct EmbeddedFile {
  std::string_view name;  // the file's base name, without extension.
  std::string_view text;
};

// data/scenarios/*.json: the paper's cases, for `reproduce`.
const std::vector<EmbeddedFile>& PaperScenarios();

}  // namespace octoarm::app
