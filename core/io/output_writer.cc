#include "core/io/output_writer.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include "core/error.h"
#include "core/io/interrupt.h"
#include "core/io/json_reader.h"
#include "core/io/number_text.h"
#include "core/version.h"

namespace fs = std::filesystem;

namespace octoarm::io {
namespace {

// Writes happen in pieces of this size: large enough for few system calls,
// small enough that the buffer stays in cache and is allocated once.
constexpr std::size_t kChunkBytes = 1 << 18;

// Incremental SHA-256 over OpenSSL's EVP interface.
class Sha256 {
 public:
  Sha256() : context_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!context_ || EVP_DigestInit_ex(context_.get(), EVP_sha256(), nullptr) != 1) {
      throw std::runtime_error("OpenSSL: cannot initialise SHA-256");
    }
  }
  void Update(std::string_view bytes) { EVP_DigestUpdate(context_.get(), bytes.data(), bytes.size()); }
  std::string HexDigest() {
    std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
    unsigned int length = 0;
    EVP_DigestFinal_ex(context_.get(), digest.data(), &length);
    static constexpr char kHex[] = "0123456789abcdef";
    std::string hex;
    for (unsigned int i = 0; i < length; ++i) {
      hex += kHex[digest[i] >> 4];
      hex += kHex[digest[i] & 15];
    }
    return hex;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context_;
};

void HashFileInto(const fs::path& path, Sha256& hash) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open file");
  std::array<char, 1 << 16> buffer{};
  while (in) {
    in.read(buffer.data(), buffer.size());
    hash.Update(std::string_view(buffer.data(), static_cast<std::size_t>(in.gcount())));
  }
}

}  // namespace

std::string Sha256OfBytes(std::string_view bytes) {
  Sha256 hash;
  hash.Update(bytes);
  return hash.HexDigest();
}

std::string Sha256OfFile(const fs::path& path) {
  Sha256 hash;
  HashFileInto(path, hash);
  return hash.HexDigest();
}

InputRecord DescribeInput(const fs::path& path) {
  if (!fs::is_directory(path)) return {path.string(), Sha256OfFile(path)};
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(path)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  Sha256 hash;
  for (const fs::path& file : files) {
    hash.Update(fs::relative(file, path).generic_string());
    hash.Update(std::string_view("\0", 1));
    HashFileInto(file, hash);
  }
  return {path.string(), hash.HexDigest()};
}

AtomicFile::AtomicFile(const fs::path& path) : path_(path) {
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw std::runtime_error(path.string() + ": cannot create folder: " + error.message());
  // Hidden temporary beside the target, so the rename stays on one file
  // system; registered before it is created, so an interruption cannot
  // leave it behind.
  pending_ = std::make_unique<PendingFile>(folder, path.filename().string());
  temp_ = pending_->path();
  fd_ = open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    temp_.clear();
    throw std::runtime_error(path.string() + ": cannot create a temporary file: " + std::strerror(errno));
  }
}

AtomicFile::~AtomicFile() {
  if (fd_ >= 0) close(fd_);
  if (!temp_.empty()) unlink(temp_.c_str());
}

void AtomicFile::Fail(const std::string& what) {
  const std::string reason = std::strerror(errno);
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  unlink(temp_.c_str());
  temp_.clear();
  throw std::runtime_error(path_.string() + ": " + what + ": " + reason);
}

void AtomicFile::WriteOut(std::string_view bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = write(fd_, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
}

void AtomicFile::Write(std::string_view bytes) {
  WriteOut(text);
  text.clear();  // keeps its capacity: the next chunk reuses the memory.
  WriteOut(bytes);
}

void AtomicFile::Spill() {
  if (text.capacity() < kChunkBytes) text.reserve(kChunkBytes + kChunkBytes / 4);
  if (text.size() >= kChunkBytes) Write({});
}

void AtomicFile::Commit() {
  Write({});
  const int fd = fd_;
  fd_ = -1;
  if (close(fd) != 0) Fail("close failed");
  if (std::rename(temp_.c_str(), path_.c_str()) != 0) Fail("cannot replace the file");
  temp_.clear();
  pending_.reset();
}

void WriteFileAtomic(const fs::path& path, std::string_view contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
}

namespace {

bool AllFinite(const nlohmann::json& value) {
  if (value.is_number_float()) return std::isfinite(value.get<double>());
  if (value.is_structured()) {
    for (const nlohmann::json& item : value) {
      if (!AllFinite(item)) return false;
    }
  }
  return true;
}

}  // namespace

void CheckAllFinite(const nlohmann::json& value, const std::string& path) {
  // Paths are built only on the way to a non-finite number: an output holds
  // hundreds of thousands of numbers.
  if (AllFinite(value)) return;
  if (value.is_number_float()) {
    if (!std::isfinite(value.get<double>())) {
      throw std::runtime_error("refusing to write a non-finite number at " + (path.empty() ? "<root>" : path));
    }
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i) CheckAllFinite(value[i], IndexPath(path, i));
  } else if (value.is_object()) {
    for (const auto& [key, item] : value.items()) CheckAllFinite(item, ChildPath(path, key));
  }
}

void AppendJsonNumber(double number, int significant_digits, std::string& out) {
  char text[32];
  const auto result = significant_digits > 0 ? std::to_chars(text, text + sizeof text, number,
                                                             std::chars_format::general, significant_digits)
                                             : std::to_chars(text, text + sizeof text, number);
  out.append(text, result.ptr);
  // "1e-05" and "3" read back as numbers, but a float stays a float.
  if (std::find_if(text, result.ptr, [](char c) { return c == '.' || c == 'e'; }) == result.ptr) out += ".0";
}

namespace {

// `sink`, when given, is the sink whose text `out` is: spilled between the
// items of arrays, so that a long series (a bend track's) is not held whole
// as text.
void AppendJson(const nlohmann::json& value, int digits, std::string& out, TextSink* sink = nullptr);

// An object, each member with the digits `digits_of` gives its key.
template <typename DigitsOf>
void AppendObject(const nlohmann::json& value, const DigitsOf& digits_of, std::string& out, TextSink* sink = nullptr) {
  out += '{';
  bool first = true;
  for (const auto& [key, item] : value.items()) {
    if (!first) out += ',';
    first = false;
    out += nlohmann::json(key).dump();
    out += ':';
    AppendJson(item, digits_of(key), out, sink);
  }
  out += '}';
}

void AppendJson(const nlohmann::json& value, int digits, std::string& out, TextSink* sink) {
  switch (value.type()) {
    case nlohmann::json::value_t::object:
      AppendObject(
          value, [digits](const std::string&) { return digits; }, out, sink);
      break;
    case nlohmann::json::value_t::array: {
      out += '[';
      bool first = true;
      for (const nlohmann::json& item : value) {
        if (!first) out += ',';
        first = false;
        AppendJson(item, digits, out, sink);
        if (sink) sink->Spill();
      }
      out += ']';
      break;
    }
    case nlohmann::json::value_t::number_float:
      AppendJsonNumber(value.get<double>(), digits, out);
      break;
    default:
      out += value.dump();
  }
}

// Leaves of `value`: about how many numbers the text will hold.
std::size_t CountLeaves(const nlohmann::json& value) {
  if (!value.is_structured()) return 1;
  std::size_t count = 0;
  for (const nlohmann::json& item : value) count += CountLeaves(item);
  return count;
}

// The digits apply to the per-frame series only; provenance, options and
// the resolved scenario stay exact, so they compare equal when read back.
int DigitsOfMember(const std::string& key, int significant_digits) {
  return key == "frames" || key == "bend" ? significant_digits : 0;
}

}  // namespace

std::string DumpJson(const nlohmann::json& value, int significant_digits) {
  std::string out;
  // One allocation for the whole text instead of a copy at every doubling.
  out.reserve(24 * CountLeaves(value) + 1024);
  if (significant_digits <= 0 || !value.is_object()) {
    AppendJson(value, significant_digits, out);
    return out;
  }
  AppendObject(
      value, [significant_digits](const std::string& key) { return DigitsOfMember(key, significant_digits); }, out);
  return out;
}

void WriteJsonOutput(const fs::path& path, const std::string& kind, nlohmann::json body,
                     const std::vector<InputRecord>& inputs, int significant_digits,
                     const std::vector<JsonText>& texts) {
  nlohmann::json document = nlohmann::json::object();
  document["schema"] = "octoarm." + kind + "/1";
  document["octoarm_version"] = Version();
  nlohmann::json records = nlohmann::json::array();
  for (const InputRecord& input : inputs) records.push_back({{"path", input.path}, {"sha256", input.sha256}});
  document["inputs"] = records;
  for (auto& [key, item] : body.items()) document[key] = std::move(item);
  CheckAllFinite(document);

  // Members of the tree and texts, merged in key order (the tree's own order).
  std::vector<const JsonText*> sorted;
  for (const JsonText& text : texts) {
    if (document.contains(text.key)) throw std::logic_error("WriteJsonOutput: member " + text.key + " given twice");
    sorted.push_back(&text);
  }
  std::sort(sorted.begin(), sorted.end(), [](const JsonText* a, const JsonText* b) { return a->key < b->key; });
  AtomicFile file(path);
  std::string& out = file.text;
  out += '{';
  auto next = sorted.begin();
  bool first = true;
  auto key_of = [&](const std::string& key) {
    if (!first) out += ',';
    first = false;
    out += nlohmann::json(key).dump();
    out += ':';
  };
  auto write_text = [&](const JsonText& text) {
    key_of(text.key);
    text.write(file);
  };
  for (const auto& [key, item] : document.items()) {
    for (; next != sorted.end() && (*next)->key < key; ++next) write_text(**next);
    key_of(key);
    AppendJson(item, DigitsOfMember(key, significant_digits), out, &file);
    file.Spill();
  }
  for (; next != sorted.end(); ++next) write_text(**next);
  out += "}\n";
  file.Commit();
}

}  // namespace octoarm::io
