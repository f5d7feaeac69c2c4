// Chunk validation (core/replay/chunk_validation.h ValidateChunk, what the DDS edge and the
// replay tables run) on a ChunkView built from the input:
//   u32 obs_dim · u32 act_dim · u32 num_steps · u32 max_steps · u8 evaluation · u32 table obs_dim
//   · u32 table act_dim · then, for each array in ChunkView order, u32 length · elements.
// Every span points at a buffer of exactly its length, as a DDS sample's sequences would.
// Kept in one file so it follows the function if the chunk checks move.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

#include "core/replay/chunk_validation.h"

namespace {

class Input {
 public:
  explicit Input(std::string_view in) : in_(in) {}
  template <typename T>
  T Get() {
    T v{};
    const size_t k = std::min(sizeof v, in_.size());
    std::memcpy(&v, in_.data(), k);
    in_.remove_prefix(k);
    return v;
  }
  template <typename T>
  std::vector<T> Array() {
    const uint32_t n = std::min<uint32_t>(Get<uint32_t>(), 1u << 18);
    std::vector<T> v(n);
    const size_t k = std::min(size_t{n} * sizeof(T), in_.size());
    if (k != 0) std::memcpy(v.data(), in_.data(), k);
    in_.remove_prefix(k);
    return v;
  }

 private:
  std::string_view in_;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Input in(std::string_view(reinterpret_cast<const char*>(data), size));
  apprentice::replay::ChunkView c;
  c.sender_id = "actor-0";
  c.obs_dim = in.Get<uint32_t>();
  c.act_dim = in.Get<uint32_t>();
  c.num_steps = in.Get<uint32_t>();
  const uint32_t max_steps = in.Get<uint32_t>();
  c.evaluation = (in.Get<uint8_t>() & 1) != 0;
  const uint32_t table_obs_dim = in.Get<uint32_t>();
  const uint32_t table_act_dim = in.Get<uint32_t>();
  const auto obs = in.Array<float>();
  const auto act = in.Array<float>();
  const auto rew = in.Array<float>();
  const auto dense = in.Array<float>();
  const auto logp = in.Array<float>();
  const auto flags = in.Array<uint8_t>();
  const auto boundaries = in.Array<uint32_t>();
  const auto bnext = in.Array<float>();
  c.observations = obs;
  c.actions = act;
  c.rewards = rew;
  c.dense_rewards = dense;
  c.behaviour_log_probs = logp;
  c.step_flags = flags;
  c.boundary_steps = boundaries;
  c.boundary_next_observations = bnext;
  apprentice::replay::ChunkLimits limits;
  limits.obs_dim = table_obs_dim;
  limits.act_dim = table_act_dim;
  limits.max_steps = max_steps;
  (void)apprentice::replay::ValidateChunk(c, limits);
  return 0;
}
