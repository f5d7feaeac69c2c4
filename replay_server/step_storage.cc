#include "replay_server/step_storage.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/common/error.h"

namespace apprentice::replay {
namespace {

template <typename T>
std::unique_ptr<T[]> Column(size_t n) {
  // Uninitialised on purpose: pages become resident only when a step is written.
  return std::make_unique_for_overwrite<T[]>(std::max<size_t>(n, 1));
}

[[noreturn]] void Corrupt(const std::string& what) {
  throw Error(ErrorCode::kCorrupt, "replay storage snapshot: " + what);
}

}  // namespace

// ---------------------------------------------------------------- BoundaryStore

void StepStorage::BoundaryStore::Grow() {
  const size_t new_cap = std::max<size_t>(64, cap_ * 2);
  std::vector<uint64_t> owner(new_cap), successor(new_cap);
  std::vector<float> obs(new_cap * obs_dim_);
  for (size_t i = 0; i < size_; ++i) {
    owner[i] = owner_[Pos(i)];
    successor[i] = successor_[Pos(i)];
    std::memcpy(obs.data() + i * obs_dim_, obs_.data() + Pos(i) * obs_dim_,
                obs_dim_ * sizeof(float));
  }
  owner_ = std::move(owner);
  successor_ = std::move(successor);
  obs_ = std::move(obs);
  cap_ = new_cap;
  head_ = 0;
}

void StepStorage::BoundaryStore::Push(uint64_t owner, const float* next_obs) {
  if (size_ == cap_) Grow();
  const size_t pos = Pos(size_);
  owner_[pos] = owner;
  successor_[pos] = kNoKey;
  std::memcpy(obs_.data() + pos * obs_dim_, next_obs, obs_dim_ * sizeof(float));
  ++size_;
}

void StepStorage::BoundaryStore::PopOwnersBelow(uint64_t key) {
  while (size_ > 0 && owner_[head_] < key) {
    head_ = (head_ + 1) % cap_;
    --size_;
  }
}

size_t StepStorage::BoundaryStore::LowerBound(uint64_t owner) const {
  size_t lo = 0, hi = size_;
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (owner_[Pos(mid)] < owner)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

long StepStorage::BoundaryStore::Find(uint64_t owner) const {
  const size_t lo = LowerBound(owner);
  return (lo < size_ && owner_[Pos(lo)] == owner) ? static_cast<long>(lo) : -1;
}

// ---------------------------------------------------------------- StepStorage

StepStorage::StepStorage(const StorageLayout& layout)
    : layout_(layout), demo_boundaries_(layout.obs_dim), boundaries_(layout.obs_dim) {
  if (layout.obs_dim == 0 || layout.act_dim == 0) {
    throw Error(ErrorCode::kInvalidArgument, "replay storage: obs_dim and act_dim must be > 0");
  }
  if (layout.capacity == 0) {
    throw Error(ErrorCode::kInvalidArgument, "replay storage: capacity must be > 0");
  }
  const size_t n = num_slots();
  obs_ = Column<float>(n * layout.obs_dim);
  act_ = Column<float>(n * layout.act_dim);
  rewards_ = Column<float>(n);
  dense_ = Column<float>(n);
  if (layout.store_log_probs) log_probs_ = Column<float>(n);
  flags_ = Column<uint8_t>(n);
  versions_ = Column<uint32_t>(n);
}

size_t StepStorage::BytesPerSlot(const StorageLayout& l) {
  return 4 * (l.obs_dim + l.act_dim) + 4 + 4 + (l.store_log_probs ? 4 : 0) + 1 + 4;
}

size_t StepStorage::SlotOf(uint64_t key) const {
  if (key < demo_count_) return static_cast<size_t>(key);
  return static_cast<size_t>(demo_count_ + (key - demo_count_) % layout_.capacity);
}

uint64_t StepStorage::KeyOfSlot(size_t slot) const {
  if (slot < demo_count_) return slot;
  const uint64_t c = layout_.capacity;
  const uint64_t oldest_slot = (oldest_key_ - demo_count_) % c;
  const uint64_t offset = ((slot - demo_count_) + c - oldest_slot) % c;
  return oldest_key_ + offset;
}

std::span<const float> StepStorage::observation(uint64_t key) const {
  return {obs_.get() + SlotOf(key) * layout_.obs_dim, layout_.obs_dim};
}

std::span<const float> StepStorage::action(uint64_t key) const {
  return {act_.get() + SlotOf(key) * layout_.act_dim, layout_.act_dim};
}

std::span<const float> StepStorage::boundary_next_observation(uint64_t key) const {
  if (!Contains(key) || !(flags(key) & step_flags::kBoundary)) return {};
  const BoundaryStore& b = BoundariesFor(key);
  const long i = b.Find(key);
  if (i < 0) return {};
  return {b.next_obs(static_cast<size_t>(i)), layout_.obs_dim};
}

void StepStorage::WriteStep(uint64_t key, const float* obs, const float* act, float reward,
                            float dense, const float* log_prob, uint8_t flags, uint64_t version) {
  const size_t s = SlotOf(key);
  std::memcpy(obs_.get() + s * layout_.obs_dim, obs, layout_.obs_dim * sizeof(float));
  std::memcpy(act_.get() + s * layout_.act_dim, act, layout_.act_dim * sizeof(float));
  rewards_[s] = reward;
  dense_[s] = dense;
  if (log_probs_) log_probs_[s] = log_prob != nullptr ? *log_prob : 0.0f;
  if (log_prob == nullptr || !log_probs_) flags &= static_cast<uint8_t>(~step_flags::kHasLogProb);
  flags_[s] = flags;
  // Policy versions are counted in publications; 2^32 of them is far beyond any run.
  versions_[s] = static_cast<uint32_t>(std::min<uint64_t>(version, UINT32_MAX));
}

void StepStorage::LoadDemos(const demos::DemoDataset& data) {
  if (demos_loaded_ || next_key_ != demo_count_ || agent_size() != 0) {
    throw Error(ErrorCode::kInvalidArgument, "replay storage: demos must be loaded once, first");
  }
  if (data.obs_dim != static_cast<int>(layout_.obs_dim) ||
      data.act_dim != static_cast<int>(layout_.act_dim)) {
    throw Error(ErrorCode::kInvalidArgument,
                "replay storage: demo dims obs " + std::to_string(data.obs_dim) + " act " +
                    std::to_string(data.act_dim) + " do not match the table's obs " +
                    std::to_string(layout_.obs_dim) + " act " + std::to_string(layout_.act_dim));
  }
  if (data.size() > layout_.demo_capacity) {
    throw Error(ErrorCode::kInvalidArgument, "replay storage: " + std::to_string(data.size()) +
                                                 " demo rows exceed demo capacity " +
                                                 std::to_string(layout_.demo_capacity));
  }
  demo_count_ = data.size();  // keys of demo rows are their row numbers
  oldest_key_ = next_key_ = demo_count_;
  const bool dense = !data.dense_rewards.empty();
  for (const demos::Episode& e : data.Episodes()) {
    for (size_t row = e.begin; row < e.end; ++row) {
      uint8_t f = step_flags::kDemo;
      if (row == e.begin) f |= step_flags::kFirst;
      if (row + 1 == e.end) {
        f |= step_flags::kBoundary |
             (e.terminated ? step_flags::kTerminated : step_flags::kTruncated);
        demo_boundaries_.Push(row, data.next_observation(row));
      }
      WriteStep(row, data.observation(row), data.action(row), data.rewards[row],
                dense ? data.dense_rewards[row] : data.rewards[row], nullptr, f, 0);
    }
  }
  demos_loaded_ = true;
}

void StepStorage::EvictOldest(size_t count) {
  count = std::min(count, agent_size());
  oldest_key_ += count;
  boundaries_.PopOwnersBelow(oldest_key_);
}

AppendResult StepStorage::Append(const ChunkView& c) {
  const size_t t = c.num_steps;
  if (t == 0 || t > layout_.capacity) {
    throw Error(ErrorCode::kInvalidArgument, "replay storage: chunk of " + std::to_string(t) +
                                                 " steps does not fit capacity " +
                                                 std::to_string(layout_.capacity));
  }
  AppendResult result;
  if (agent_size() + t > layout_.capacity) {
    result.evicted = agent_size() + t - layout_.capacity;
    EvictOldest(result.evicted);
  }
  result.first_key = next_key_;
  result.count = t;
  const uint32_t od = layout_.obs_dim;
  const uint32_t ad = layout_.act_dim;

  std::string stream_id;
  if (layout_.link_chunks) {
    stream_id.reserve(c.sender_id.size() + 12);
    stream_id.append(c.sender_id).append("/").append(std::to_string(c.env_index));
    auto it = streams_.find(stream_id);
    if (it != streams_.end() && !(c.step_flags[0] & step_flags::kFirst) &&
        it->second.episode_id == c.episode_id && Contains(it->second.last_key) &&
        !(flags(it->second.last_key) & step_flags::kEnd)) {
      const long rec = boundaries_.Find(it->second.last_key);
      // Link only when the chunk really continues where the previous one stopped.
      if (rec >= 0 && std::memcmp(boundaries_.next_obs(static_cast<size_t>(rec)),
                                  c.observations.data(), od * sizeof(float)) == 0) {
        boundaries_.set_successor(static_cast<size_t>(rec), result.first_key);
        result.linked = true;
        result.linked_owner = it->second.last_key;
      }
    }
  }

  const bool has_logp = !c.behaviour_log_probs.empty();
  size_t b = 0;
  for (size_t i = 0; i < t; ++i) {
    uint8_t f = c.step_flags[i] & step_flags::kWireMask;
    const bool listed = b < c.boundary_steps.size() && c.boundary_steps[b] == i;
    // Only ends and the chunk's last step need their own next observation; other listed
    // boundaries are followed by their successor row anyway.
    if (listed && ((f & step_flags::kEnd) || i + 1 == t)) {
      f |= step_flags::kBoundary;
      boundaries_.Push(next_key_, c.boundary_next_observations.data() + b * od);
    }
    if (listed) ++b;
    if (has_logp) f |= step_flags::kHasLogProb;
    WriteStep(next_key_, c.observations.data() + i * od, c.actions.data() + i * ad, c.rewards[i],
              c.dense_rewards[i], has_logp ? &c.behaviour_log_probs[i] : nullptr, f,
              c.policy_version);
    ++next_key_;
  }

  if (layout_.link_chunks) {
    if (c.step_flags[t - 1] & step_flags::kEnd) {
      streams_.erase(stream_id);
    } else {
      // episode_id is the episode of the chunk's first step; the actor counts one more per
      // episode end, so the last step belongs to episode_id + (ends before it).
      uint64_t last_episode = c.episode_id;
      for (size_t i = 0; i + 1 < t; ++i) {
        if (c.step_flags[i] & step_flags::kEnd) ++last_episode;
      }
      streams_[stream_id] = StreamState{last_episode, next_key_ - 1};
    }
    if (streams_.size() > 4096) {
      std::erase_if(streams_, [this](const auto& kv) { return !Contains(kv.second.last_key); });
    }
  }
  return result;
}

size_t StepStorage::ReadSequence(uint64_t key, size_t n, const SequenceOut& out) const {
  if (!Contains(key) || n == 0) {
    throw Error(ErrorCode::kInternal, "replay storage: ReadSequence on a dead key or n == 0");
  }
  const uint32_t od = layout_.obs_dim;
  const uint32_t ad = layout_.act_dim;
  uint64_t cur = key;
  std::memcpy(out.observations, obs_.get() + SlotOf(cur) * od, od * sizeof(float));
  size_t len = 0;
  while (true) {
    const size_t s = SlotOf(cur);
    std::memcpy(out.actions + len * ad, act_.get() + s * ad, ad * sizeof(float));
    out.rewards[len] = rewards_[s];
    out.dense_rewards[len] = dense_[s];
    if (out.log_probs != nullptr) out.log_probs[len] = log_probs_ ? log_probs_[s] : 0.0f;
    const uint8_t f = flags_[s];
    out.flags[len] = f & step_flags::kWireMask;
    ++len;
    float* next_row = out.observations + len * od;
    if (f & step_flags::kBoundary) {
      const BoundaryStore& bs = BoundariesFor(cur);
      const long rec = bs.Find(cur);
      if (rec < 0) throw Error(ErrorCode::kInternal, "replay storage: boundary record missing");
      std::memcpy(next_row, bs.next_obs(static_cast<size_t>(rec)), od * sizeof(float));
      if ((f & step_flags::kEnd) || len == n) break;
      const uint64_t succ = bs.successor(static_cast<size_t>(rec));
      if (succ == kNoKey || !Contains(succ)) break;
      cur = succ;
    } else {
      // Within a chunk: the successor is the next key, live because it is newer.
      const uint64_t nxt = cur + 1;
      std::memcpy(next_row, obs_.get() + SlotOf(nxt) * od, od * sizeof(float));
      if (len == n) break;
      cur = nxt;
    }
  }
  return len;
}

StorageSnapshot StepStorage::SnapshotFrom(uint64_t from_key, bool with_demos) const {
  StorageSnapshot s;
  s.layout = layout_;
  s.demo_count = demo_count_;
  s.oldest_key = oldest_key_;
  s.next_key = next_key_;
  const uint64_t first = std::max(from_key, oldest_key_);
  const size_t n = static_cast<size_t>((with_demos ? demo_count_ : 0) +
                                       (next_key_ - std::min(first, next_key_)));
  const uint32_t od = layout_.obs_dim, ad = layout_.act_dim;
  s.observations.resize(n * od);
  s.actions.resize(n * ad);
  s.rewards.resize(n);
  s.dense_rewards.resize(n);
  if (log_probs_) s.log_probs.resize(n);
  s.flags.resize(n);
  s.policy_versions.resize(n);
  size_t row = 0;
  auto copy = [&](uint64_t key) {
    const size_t slot = SlotOf(key);
    std::memcpy(&s.observations[row * od], obs_.get() + slot * od, od * sizeof(float));
    std::memcpy(&s.actions[row * ad], act_.get() + slot * ad, ad * sizeof(float));
    s.rewards[row] = rewards_[slot];
    s.dense_rewards[row] = dense_[slot];
    if (log_probs_) s.log_probs[row] = log_probs_[slot];
    s.flags[row] = flags_[slot];
    s.policy_versions[row] = versions_[slot];
    ++row;
  };
  if (with_demos) {
    for (uint64_t k = 0; k < demo_count_; ++k) copy(k);
  }
  for (uint64_t k = first; k < next_key_; ++k) copy(k);
  for (const BoundaryStore* b : {&demo_boundaries_, &boundaries_}) {
    if (b == &demo_boundaries_ && !with_demos) continue;
    for (size_t i = b == &boundaries_ ? b->LowerBound(first) : 0; i < b->size(); ++i) {
      s.boundary_owner.push_back(b->owner(i));
      s.boundary_successor.push_back(b->successor(i));
      s.boundary_next_obs.insert(s.boundary_next_obs.end(), b->next_obs(i), b->next_obs(i) + od);
    }
  }
  for (const auto& [id, st] : streams_) s.streams.push_back({id, st.episode_id, st.last_key});
  return s;
}

void StepStorage::Restore(const StorageSnapshot& s) {
  const uint32_t od = layout_.obs_dim, ad = layout_.act_dim;
  if (s.layout.obs_dim != od || s.layout.act_dim != ad) {
    throw Error(ErrorCode::kLayoutMismatch,
                "replay storage snapshot has obs " + std::to_string(s.layout.obs_dim) + " act " +
                    std::to_string(s.layout.act_dim) + ", table has obs " + std::to_string(od) +
                    " act " + std::to_string(ad));
  }
  if (s.oldest_key < s.demo_count || s.next_key < s.oldest_key) Corrupt("key range");
  const uint64_t agents = s.next_key - s.oldest_key;
  if (s.demo_count > layout_.demo_capacity) Corrupt("more demos than the table's demo capacity");
  if (agents > layout_.capacity) {
    throw Error(ErrorCode::kInvalidArgument, "replay checkpoint holds " + std::to_string(agents) +
                                                 " agent steps, more than the table's capacity " +
                                                 std::to_string(layout_.capacity));
  }
  const size_t n = static_cast<size_t>(s.demo_count + agents);
  if (s.observations.size() != n * od || s.actions.size() != n * ad || s.rewards.size() != n ||
      s.dense_rewards.size() != n || s.flags.size() != n || s.policy_versions.size() != n ||
      (!s.log_probs.empty() && s.log_probs.size() != n)) {
    Corrupt("column sizes do not match the key range");
  }
  const size_t nb = s.boundary_owner.size();
  if (s.boundary_successor.size() != nb || s.boundary_next_obs.size() != nb * od) {
    Corrupt("boundary record sizes");
  }
  demo_count_ = s.demo_count;
  oldest_key_ = s.oldest_key;
  next_key_ = s.next_key;
  demos_loaded_ = s.demo_count > 0;
  size_t row = 0;
  auto put = [&](uint64_t key) {
    WriteStep(key, &s.observations[row * od], &s.actions[row * ad], s.rewards[row],
              s.dense_rewards[row], s.log_probs.empty() ? nullptr : &s.log_probs[row], s.flags[row],
              s.policy_versions[row]);
    flags_[SlotOf(key)] =
        log_probs_ ? s.flags[row] : static_cast<uint8_t>(s.flags[row] & ~step_flags::kHasLogProb);
    ++row;
  };
  for (uint64_t k = 0; k < demo_count_; ++k) put(k);
  for (uint64_t k = oldest_key_; k < next_key_; ++k) put(k);
  demo_boundaries_.Clear();
  boundaries_.Clear();
  uint64_t previous = 0;
  size_t boundary_flags = 0;
  for (uint64_t k = 0; k < demo_count_; ++k)
    boundary_flags += (flags(k) & step_flags::kBoundary) != 0;
  for (uint64_t k = oldest_key_; k < next_key_; ++k)
    boundary_flags += (flags(k) & step_flags::kBoundary) != 0;
  if (boundary_flags != nb) Corrupt("boundary records do not match the boundary steps");
  for (size_t i = 0; i < nb; ++i) {
    const uint64_t owner = s.boundary_owner[i];
    if ((i > 0 && owner <= previous) || !Contains(owner) ||
        !(flags(owner) & step_flags::kBoundary)) {
      Corrupt("boundary record for a step that is no boundary");
    }
    previous = owner;
    BoundaryStore& b = IsDemoKey(owner) ? demo_boundaries_ : boundaries_;
    b.Push(owner, &s.boundary_next_obs[i * od]);
    b.set_successor(b.size() - 1, s.boundary_successor[i]);
  }
  streams_.clear();
  for (const auto& st : s.streams) streams_[st.id] = StreamState{st.episode_id, st.last_key};
}

}  // namespace apprentice::replay
