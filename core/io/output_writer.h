#pragma once
// Output files (SPEC.md, "Outputs"): JSON with `schema`, `octoarm_version`
// and `inputs` (path and SHA-256 of everything the file was made from),
// written atomically so a failed run never leaves a half-written file and
// never destroys the previous one.

#include <filesystem>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace octoarm::io {

class PendingFile;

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

// Text written in pieces. Writers append to `text` and call Spill() between
// items; a plain TextSink keeps all of it, a file hands full chunks on, so a
// long series is never held whole in memory.
class TextSink {
 public:
  virtual ~TextSink() = default;
  virtual void Spill() {}
  std::string text;
};

// A file written as WriteFileAtomic writes it, in chunks: the text goes to a
// temporary beside `path`, Commit() renames it over `path`; destroyed
// without Commit() (an exception on the way), the temporary is removed and
// `path` is untouched. Throws std::runtime_error naming the path.
class AtomicFile : public TextSink {
 public:
  explicit AtomicFile(const std::filesystem::path& path);
  ~AtomicFile() override;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void Spill() override;  // writes `text` out once it holds a chunk.
  void Commit();
  // Writes `text`, then `bytes`, out now.
  void Write(std::string_view bytes);

 private:
  void WriteOut(std::string_view bytes);
  [[noreturn]] void Fail(const std::string& what);
  std::filesystem::path path_;
  std::unique_ptr<PendingFile> pending_;  // removes the temporary on an interruption
  std::string temp_;
  int fd_ = -1;
};

// Writes `contents` to a temporary file beside `path` and renames it over
// `path`: a reader, or a run killed at any point, sees the old file or the
// new one, never a part. On any failure the old file is untouched and the
// temporary is removed; throws std::runtime_error naming the path. Not
// flushed to disk (fsync): that guards against a power cut, not a failed
// run, and costs more than writing a simulation's output.
void WriteFileAtomic(const std::filesystem::path& path, std::string_view contents);

// A JSON member written as text (a long per-frame series, written without
// building a JSON tree of it): its key and what appends its value's JSON.
struct JsonText {
  std::string key;
  std::function<void(TextSink& out)> write;
};

// Stamps `body` with schema "octoarm.<kind>/1", octoarm_version and inputs,
// refuses non-finite numbers (nlohmann would write them as null), and
// writes it atomically, compact. `significant_digits` > 0 writes every
// non-integer number of the top-level `frames` and `bend` with at most that
// many significant digits (what a solution's accuracy carries); everything
// else, and every number with 0, in the shortest text that reads back exactly.
// `texts` are top-level members beside body's, in key order with them (their
// numbers are the writer's: AppendJsonNumber).
void WriteJsonOutput(const std::filesystem::path& path, const std::string& kind, nlohmann::json body,
                     const std::vector<InputRecord>& inputs, int significant_digits = 0,
                     const std::vector<JsonText>& texts = {});

// `value` as compact JSON, as WriteJsonOutput writes it.
std::string DumpJson(const nlohmann::json& value, int significant_digits = 0);

// Appends `number` as WriteJsonOutput writes it: the shortest text that
// reads back exactly, or `significant_digits` > 0 of them; a float always
// reads back as one ("3.0", not "3"). `number` must be finite.
void AppendJsonNumber(double number, int significant_digits, std::string& out);
// The same into `out` (at least 32 chars); returns the end of the text.
char* FormatJsonNumber(double number, int significant_digits, char* out);

// Throws std::runtime_error naming the first JSON path that holds a NaN or infinity.
void CheckAllFinite(const nlohmann::json& value, const std::string& path = "");

}  // namespace octoarm::io
