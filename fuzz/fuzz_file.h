#pragma once
// What the fuzz targets share: the readers take files, so each input is
// written to a private temporary folder first, and any exception other
// than InputError (the one-line error a user gets) is a finding.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"

namespace octoarm::fuzz {

// A folder of this process's own, made once.
inline const std::filesystem::path& Folder() {
  static const std::filesystem::path folder = [] {
    const auto path = std::filesystem::temp_directory_path() / ("octoarm-fuzz-" + std::to_string(getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

inline std::string WriteInput(const std::string& name, const std::string& bytes) {
  const std::filesystem::path path = Folder() / name;
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<long>(bytes.size()));
  return path.string();
}

// Runs `parse`; an InputError is the expected outcome of a bad input, any
// other exception escapes the readers' promise and aborts (a finding).
template <typename Parse>
void ExpectOnlyInputErrors(Parse&& parse) {
  try {
    parse();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "not an InputError: %s\n", e.what());
    std::abort();
  }
}

}  // namespace octoarm::fuzz
