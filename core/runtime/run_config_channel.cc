#include "core/runtime/run_config_channel.h"

#include <spdlog/spdlog.h>

#include "core/common/error.h"
#include "core/dds/reader.h"
#include "core/dds/validation.h"

namespace apprentice::runtime {

RunConfigPublisher::RunConfigPublisher(dds::Node& node) : writer_(node) {}

void RunConfigPublisher::Publish(const Config& config) {
  std::string yaml = config.ToYaml();
  dds::RunConfig sample{};
  sample.config_version = ++version_;
  sample.config_hash = Fnv1a64(yaml);
  sample.config_yaml = yaml.data();
  writer_.Write(sample);
}

std::optional<Config> WaitForRunConfig(dds::Node& node, std::chrono::milliseconds timeout) {
  dds::Reader<dds::RunConfig> reader(node);
  dds::Validator<dds::RunConfig> validator(node.run_id(), {}, nullptr);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::optional<Config> config;
  while (!config && std::chrono::steady_clock::now() < deadline) {
    if (!reader.Wait(std::chrono::milliseconds(200))) continue;
    reader.TakeValid(validator, [&](const dds::RunConfig& s) {
      try {
        config = Config::FromString(s.config_yaml, "run config topic of " + node.run_id());
      } catch (const Error& e) {
        spdlog::warn("ignoring a run config that does not parse: {}", e.what());
      }
    });
  }
  return config;
}

}  // namespace apprentice::runtime
