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
#include "core/version.h"

namespace fs = std::filesystem;

namespace octoarm::io {
namespace {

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

void WriteFileAtomic(const fs::path& path, std::string_view contents) {
  const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw std::runtime_error(path.string() + ": cannot create folder: " + error.message());
  // Hidden temporary beside the target, so the rename stays on one file
  // system; registered before it is created, so an interruption cannot
  // leave it behind.
  const PendingFile pending(folder, path.filename().string());
  const std::string& temp = pending.path();
  const int fd = open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot create a temporary file: " + std::strerror(errno));
  auto fail = [&](const std::string& what) {
    const std::string reason = std::strerror(errno);
    close(fd);
    unlink(temp.c_str());
    throw std::runtime_error(path.string() + ": " + what + ": " + reason);
  };
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = write(fd, contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    written += static_cast<std::size_t>(n);
  }
  if (fsync(fd) != 0) fail("fsync failed");
  if (close(fd) != 0) {
    unlink(temp.c_str());
    throw std::runtime_error(path.string() + ": close failed: " + std::strerror(errno));
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    unlink(temp.c_str());
    throw std::runtime_error(path.string() + ": cannot replace the file: " + reason);
  }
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

namespace {

void AppendJson(const nlohmann::json& value, int digits, std::string& out);

// An object, each member with the digits `digits_of` gives its key.
template <typename DigitsOf>
void AppendObject(const nlohmann::json& value, const DigitsOf& digits_of, std::string& out) {
  out += '{';
  bool first = true;
  for (const auto& [key, item] : value.items()) {
    if (!first) out += ',';
    first = false;
    out += nlohmann::json(key).dump();
    out += ':';
    AppendJson(item, digits_of(key), out);
  }
  out += '}';
}

void AppendJson(const nlohmann::json& value, int digits, std::string& out) {
  switch (value.type()) {
    case nlohmann::json::value_t::object:
      AppendObject(
          value, [digits](const std::string&) { return digits; }, out);
      break;
    case nlohmann::json::value_t::array: {
      out += '[';
      bool first = true;
      for (const nlohmann::json& item : value) {
        if (!first) out += ',';
        first = false;
        AppendJson(item, digits, out);
      }
      out += ']';
      break;
    }
    case nlohmann::json::value_t::number_float: {
      const double number = value.get<double>();
      char text[32];
      const auto result = digits > 0
                              ? std::to_chars(text, text + sizeof text, number, std::chars_format::general, digits)
                              : std::to_chars(text, text + sizeof text, number);
      out.append(text, result.ptr);
      // "1e-05" and "3" read back as numbers, but a float stays a float.
      if (std::find_if(text, result.ptr, [](char c) { return c == '.' || c == 'e' || c == 'n' || c == 'i'; }) ==
          result.ptr) {
        out += ".0";
      }
      break;
    }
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

}  // namespace

std::string DumpJson(const nlohmann::json& value, int significant_digits) {
  std::string out;
  // One allocation for the whole text instead of a copy at every doubling.
  out.reserve(24 * CountLeaves(value) + 1024);
  if (significant_digits <= 0 || !value.is_object()) {
    AppendJson(value, significant_digits, out);
    return out;
  }
  // The digits apply to the per-frame series only; provenance, options and
  // the resolved scenario stay exact, so they compare equal when read back.
  AppendObject(
      value,
      [significant_digits](const std::string& key) {
        return key == "frames" || key == "bend" ? significant_digits : 0;
      },
      out);
  return out;
}

void WriteJsonOutput(const fs::path& path, const std::string& kind, nlohmann::json body,
                     const std::vector<InputRecord>& inputs, int significant_digits) {
  nlohmann::json document = nlohmann::json::object();
  document["schema"] = "octoarm." + kind + "/1";
  document["octoarm_version"] = Version();
  nlohmann::json records = nlohmann::json::array();
  for (const InputRecord& input : inputs) records.push_back({{"path", input.path}, {"sha256", input.sha256}});
  document["inputs"] = records;
  for (auto& [key, item] : body.items()) document[key] = std::move(item);
  CheckAllFinite(document);
  std::string text = DumpJson(document, significant_digits);
  text += '\n';
  WriteFileAtomic(path, text);
}

}  // namespace octoarm::io
