#include "core/log/logging.h"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <memory>

namespace octoarm::log {
namespace {

Level current_level = Level::kInfo;

spdlog::logger& Logger() {
  static const std::shared_ptr<spdlog::logger> logger = [] {
    auto created = std::make_shared<spdlog::logger>("octoarm", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    created->set_pattern("%^%l%$: %v");
    created->set_level(spdlog::level::trace);
    return created;
  }();
  return *logger;
}

}  // namespace

bool ParseLevel(std::string_view text, Level& level) {
  if (text == "debug")
    level = Level::kDebug;
  else if (text == "info")
    level = Level::kInfo;
  else if (text == "warning" || text == "warn")
    level = Level::kWarning;
  else if (text == "error")
    level = Level::kError;
  else if (text == "off")
    level = Level::kOff;
  else
    return false;
  return true;
}

void SetLevel(Level level) { current_level = level; }
Level GetLevel() { return current_level; }
bool Enabled(Level level) { return level >= current_level && level != Level::kOff; }

void Write(Level level, std::string_view message) {
  switch (level) {
    case Level::kDebug:
      Logger().debug(message);
      break;
    case Level::kInfo:
      Logger().info(message);
      break;
    case Level::kWarning:
      Logger().warn(message);
      break;
    case Level::kError:
      Logger().error(message);
      break;
    case Level::kOff:
      break;
  }
}

}  // namespace octoarm::log
