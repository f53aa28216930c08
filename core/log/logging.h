#pragma once
// The one logging wrapper: stage code logs through these functions and never
// sees the backend (spdlog), so the backend can change in one place.
// Messages go to stderr; stdout stays free for a command's own output.

#include <fmt/format.h>

#include <string>
#include <string_view>

namespace octoarm::log {

enum class Level { kDebug, kInfo, kWarning, kError, kOff };

// Parses "debug", "info", "warning" (or "warn"), "error", "off"; returns false otherwise.
bool ParseLevel(std::string_view text, Level& level);
void SetLevel(Level level);
Level GetLevel();
bool Enabled(Level level);

void Write(Level level, std::string_view message);

template <typename... Args>
void Debug(fmt::format_string<Args...> format, Args&&... args) {
  if (Enabled(Level::kDebug)) Write(Level::kDebug, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void Info(fmt::format_string<Args...> format, Args&&... args) {
  if (Enabled(Level::kInfo)) Write(Level::kInfo, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void Warning(fmt::format_string<Args...> format, Args&&... args) {
  if (Enabled(Level::kWarning)) Write(Level::kWarning, fmt::format(format, std::forward<Args>(args)...));
}
template <typename... Args>
void Error(fmt::format_string<Args...> format, Args&&... args) {
  if (Enabled(Level::kError)) Write(Level::kError, fmt::format(format, std::forward<Args>(args)...));
}

}  // namespace octoarm::log
