// The MJCF files of core/envs/models, compiled into the library (embed_models.cmake generates the
// definition) so binaries find their models from any working directory.
#pragma once

#include <span>
#include <string_view>

namespace apprentice::envs {

struct EmbeddedModel {
  std::string_view name;  // file stem: "hopper" for models/hopper.xml
  std::string_view xml;
};

std::span<const EmbeddedModel> EmbeddedModels();

}  // namespace apprentice::envs
