#include "core/limits.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace octoarm {

double MemoryLimitBytes() {
  const double eight_gib = 8.0 * (1 << 30);
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page_size <= 0) return eight_gib;
  return std::min(eight_gib, 0.5 * static_cast<double>(pages) * static_cast<double>(page_size));
}

namespace {

std::string Amount(double bytes) {
  if (!std::isfinite(bytes)) return "more than 1e308 bytes";
  const double gib = bytes / (1 << 30);
  if (gib >= 1) return FormatNumber(std::round(gib)) + " GiB";
  return FormatNumber(std::max(1.0, std::round(bytes / (1 << 20)))) + " MiB";
}

}  // namespace

std::optional<std::string> MemoryExcess(double bytes, std::string_view what, std::string_view hint) {
  const double limit = MemoryLimitBytes();
  if (bytes <= limit) return std::nullopt;
  std::string message = std::string(what) + " need " + std::string(std::isfinite(bytes) ? "about " : "") +
                        Amount(bytes) + ", more than the " + Amount(limit) + " allowed";
  if (!hint.empty()) message += ": " + std::string(hint);
  return message;
}

}  // namespace octoarm
