#include "pushmog/server/config.hpp"

#include <array>
#include <utility>

namespace pushmog::server {
namespace {

constexpr std::array<std::pair<LogLevel, std::string_view>, 4> kLevelNames{{
    {LogLevel::error, "error"},
    {LogLevel::warn, "warn"},
    {LogLevel::info, "info"},
    {LogLevel::debug, "debug"},
}};

}  // namespace

std::optional<LogLevel> log_level_from_string(std::string_view text) {
  for (const auto& [level, name] : kLevelNames) {
    if (name == text) return level;
  }
  return std::nullopt;
}

std::string_view to_string(LogLevel level) {
  for (const auto& [known, name] : kLevelNames) {
    if (known == level) return name;
  }
  return "unknown";
}

}  // namespace pushmog::server
