#pragma once
// The pieces every CSV reader of core/io shares: a file's lines, one line's
// fields, a number cell.

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>
#include <vector>

namespace octoarm::io {

// The lines of a text file, a leading UTF-8 byte order mark removed; throws
// InputError naming the file when it cannot be opened or is empty.
std::vector<std::string> ReadLines(const std::string& path);

// Splits one CSV line at commas; fields may be double-quoted; each field is
// trimmed of spaces and tabs, a carriage return dropped.
std::vector<std::string> SplitCsv(const std::string& line);

// Parses the whole of `text` as a number (std::from_chars: no leading '+',
// no spaces); false when any of it is not.
template <typename Number>
bool ParseNumber(const std::string& text, Number& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && ptr == text.data() + text.size();
}
// The same, and false for inf and nan (which std::from_chars reads).
inline bool ParseFiniteNumber(const std::string& text, double& value) {
  return ParseNumber(text, value) && std::isfinite(value);
}

}  // namespace octoarm::io
