// Logging for every apprentice process: spdlog, one line per event, component name in front.
#pragma once

#include <string>

#include <spdlog/spdlog.h>

namespace apprentice {

// Sets the default logger's pattern ("[time] [component] [level] message") and level
// ("trace", "debug", "info", "warn", "error"); an unknown level is a kConfig error.
void InitLogging(const std::string& component, const std::string& level = "info");

}  // namespace apprentice
