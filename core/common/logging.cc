#include "core/common/logging.h"

#include "core/common/error.h"

namespace apprentice {

void InitLogging(const std::string& component, const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off")
    throw Error(ErrorCode::kConfig, "log level '" + level + "': expected trace, debug, info, warn or error");
  spdlog::set_pattern("[%H:%M:%S.%e] [" + component + "] [%^%l%$] %v");
  spdlog::set_level(parsed);
}

}  // namespace apprentice
