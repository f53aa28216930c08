#pragma once
// Output files (SPEC.md, "Outputs"): JSON with `schema`, `octoarm_version`
// and `inputs` (path and SHA-256 of everything the file was made from),
// written atomically so a failed run never leaves a half-written file and
// never destroys the previous one.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace octoarm::io {

// Hex SHA-256 of a file's bytes; throws InputError naming the file.
std::string Sha256OfFile(const std::filesystem::path& path);
std::string Sha256OfBytes(std::string_view bytes);

struct InputRecord {
  std::string path;
  std::string sha256;
};
// Describes an input for provenance. A folder (a session, an image
// sequence) is hashed over its sorted file names and contents.
InputRecord DescribeInput(const std::filesystem::path& path);

// Writes `contents` to a temporary file beside `path`, flushes it to disk
// and renames it over `path`. On any failure the old file is untouched and
// the temporary is removed; throws std::runtime_error naming the path.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

// Stamps `body` with schema "octoarm.<kind>/1", octoarm_version and inputs,
// refuses non-finite numbers (nlohmann would write them as null), and
// writes it atomically, compact. `significant_digits` > 0 writes every
// non-integer number of the top-level `frames` and `bend` with at most that
// many significant digits (what a solution's accuracy carries); everything
// else, and every number with 0, in the shortest text that reads back exactly.
void WriteJsonOutput(const std::filesystem::path& path, const std::string& kind, nlohmann::json body,
                     const std::vector<InputRecord>& inputs, int significant_digits = 0);

// `value` as compact JSON, as WriteJsonOutput writes it.
std::string DumpJson(const nlohmann::json& value, int significant_digits = 0);

// Throws std::runtime_error naming the first JSON path that holds a NaN or infinity.
void CheckAllFinite(const nlohmann::json& value, const std::string& path = "");

}  // namespace octoarm::io
