#include "replay_server/table.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/error.h"
#include "replay_server/prioritized_selector.h"
#include "replay_server/uniform_selector.h"

namespace apprentice::replay {
namespace {

using Clock = std::chrono::steady_clock;

RateLimiterOptions LimiterOptions(const TableOptions& o) {
  RateLimiterOptions r = o.rate_limiter;
  r.max_insert_steps = o.max_chunk_steps;
  r.max_sample_batch = o.max_batch_size;
  r.capacity = o.capacity;
  return r;
}

StorageLayout LayoutFor(const TableOptions& o, size_t demo_rows) {
  StorageLayout l;
  l.obs_dim = o.obs_dim;
  l.act_dim = o.act_dim;
  l.capacity = o.capacity;
  l.demo_capacity = demo_rows;
  l.store_log_probs = o.store_log_probs;
  l.link_chunks = true;
  return l;
}

const TableOptions& CheckOptions(const TableOptions& o) {
  auto bad = [&](const std::string& why) {
    throw Error(ErrorCode::kInvalidArgument, "replay table '" + o.name + "': " + why);
  };
  if (o.selector != "prioritized" && o.selector != "uniform") {
    bad("selector must be 'prioritized' or 'uniform', got '" + o.selector + "'");
  }
  if (o.obs_dim == 0 || o.act_dim == 0) bad("obs_dim and act_dim must be > 0");
  if (o.capacity == 0) bad("capacity must be > 0");
  if (o.max_chunk_steps == 0 || o.max_chunk_steps > o.capacity) {
    bad("max_chunk_steps must be in [1, capacity]");
  }
  if (o.max_batch_size == 0) bad("max_batch_size must be > 0");
  if (o.max_sequence_length < 2) bad("max_sequence_length must be >= 2");
  if (!(o.demo_bonus >= 0.0) || !std::isfinite(o.demo_bonus)) bad("demo_bonus must be >= 0");
  if (!(o.max_priority >= o.initial_priority) || !std::isfinite(o.max_priority)) {
    bad("max_priority must be finite and >= initial_priority");
  }
  if (!(o.initial_priority > 0.0) || !std::isfinite(o.initial_priority)) {
    bad("initial_priority must be > 0");
  }
  return o;
}

}  // namespace

void CheckTableOptions(const TableOptions& options) {
  CheckOptions(options);
  try {
    RateLimiter limiter(LimiterOptions(options));
  } catch (const Error& e) {
    throw Error(e.code(), "replay.tables." + options.name + ": " + e.what());
  }
}

const char* StatusName(Status status) {
  switch (status) {
    case Status::kOk:
      return "ok";
    case Status::kNotReady:
      return "not ready";
    case Status::kBadRequest:
      return "bad request";
    case Status::kClosed:
      return "closed";
    case Status::kRejected:
      return "rejected";
  }
  return "unknown";
}

Table::Table(TableOptions options, const demos::DemoDataset* demos)
    : options_(CheckOptions(options)),
      beta_(options_.beta0, options_.beta_anneal_batches),
      limiter_(LimiterOptions(options_)),
      rng_(options_.seed),
      max_priority_(options_.initial_priority) {
  const size_t demo_rows = demos != nullptr ? demos->size() : 0;
  storage_ = std::make_unique<StepStorage>(LayoutFor(options_, demo_rows));
  selector_ = MakeSelector(storage_->num_slots());
  stats_.name = options_.name;
  stats_.capacity = options_.capacity;
  if (demos != nullptr && demo_rows > 0) {
    storage_->LoadDemos(*demos);
    for (uint64_t k = 0; k < storage_->demo_count(); ++k) {
      selector_->Insert(storage_->SlotOf(k), max_priority_ + options_.demo_bonus);
    }
  }
}

Table::~Table() { Close(); }

std::unique_ptr<Selector> Table::MakeSelector(size_t slots) const {
  if (options_.selector == "uniform") return std::make_unique<UniformSelector>(slots);
  return std::make_unique<PrioritizedSelector>(slots, options_.alpha);
}

double Table::PriorityFor(uint64_t key, double raw) const {
  return storage_->IsDemoKey(key) ? raw + options_.demo_bonus : raw;
}

InsertResult Table::Insert(const ChunkView& chunk, std::chrono::milliseconds timeout) {
  InsertResult result;
  auto reject = [&](RejectReason reason, std::string message) {
    result.status = reason == RejectReason::kClosed ? Status::kClosed : Status::kRejected;
    result.reason = reason;
    result.message = std::move(message);
    ++stats_.rejects[static_cast<int>(reason)];
    // The replay service retries rate-limited chunks; evaluation chunks are no actor's steps.
    if (reason != RejectReason::kRateLimited && !chunk.evaluation) {
      stats_.rejected_steps += std::min<uint64_t>(chunk.num_steps, options_.max_chunk_steps);
    }
    return result;
  };
  std::optional<ChunkRejection> bad =
      ValidateChunk(chunk, {.obs_dim = options_.obs_dim,
                            .act_dim = options_.act_dim,
                            .max_dim = std::numeric_limits<uint32_t>::max(),  // exact dims
                            .max_steps = options_.max_chunk_steps});
  if (!bad && chunk.evaluation && !options_.accept_evaluation_chunks) {
    bad = ChunkRejection{RejectReason::kEvaluation, "evaluation chunk"};
  }
  std::unique_lock lock(mu_);
  if (bad) return reject(bad->reason, bad->message);
  const uint64_t steps = chunk.num_steps;
  auto admitted = [&] {
    if (closed_) return true;
    const uint64_t size = storage_->agent_size();
    if (defer_inserts_ && size + steps > limiter_.options().min_size_to_sample) return false;
    return limiter_.CanInsert(size, steps);
  };
  if (!admitted()) {
    ++stats_.rate_limiter_waits;
    const auto start = Clock::now();
    ++waiting_inserts_;
    const bool ok = cv_.wait_for(lock, timeout, admitted);
    --waiting_inserts_;
    stats_.rate_limiter_wait_s += std::chrono::duration<double>(Clock::now() - start).count();
    if (!ok) return reject(RejectReason::kRateLimited, "rate limiter: " + limiter_.Describe());
  }
  if (closed_) return reject(RejectReason::kClosed, "table closed");

  std::unique_lock data(data_mu_);  // waits for the copies already running; mu_ keeps new ones out
  const AppendResult appended = storage_->Append(chunk);
  // Slots of evicted keys are exactly the ones the new keys take: Insert overwrites them. The
  // new keys' slots are contiguous but for one wrap at the ring's end.
  for (size_t i = 0; i < appended.count;) {
    const size_t slot = storage_->SlotOf(appended.first_key + i);
    size_t run = 1;
    while (i + run < appended.count &&
           storage_->SlotOf(appended.first_key + i + run) == slot + run) {
      ++run;
    }
    selector_->InsertRange(slot, slot + run, max_priority_);
    i += run;
  }
  limiter_.Inserted(appended.count);
  limiter_.Deleted(appended.evicted);
  stats_.total_inserts += appended.count;
  stats_.evicted += appended.evicted;
  ++stats_.chunks_inserted;
  stats_.chunks_linked += appended.linked ? 1 : 0;
  if (tracking_ && appended.linked && appended.linked_owner < changes_from_) {
    link_owners_.push_back(appended.linked_owner);
    link_successors_.push_back(appended.first_key);
  }
  data.unlock();
  lock.unlock();
  cv_.notify_all();
  result.first_key = appended.first_key;
  result.count = appended.count;
  return result;
}

Status Table::Sample(const SampleSpec& spec, SampleBatch* out, std::string* message) {
  auto fail = [&](Status s, std::string why) {
    if (message != nullptr) *message = std::move(why);
    return s;
  };
  const uint32_t b = spec.batch_size;
  const uint32_t seq_len = spec.sequence_length;
  const float f = spec.min_demo_fraction;
  if (b == 0 || b > options_.max_batch_size || seq_len < 2 ||
      seq_len > options_.max_sequence_length || !(f >= 0.0f && f <= 1.0f)) {
    std::lock_guard lock(mu_);
    ++stats_.bad_requests;
    return fail(Status::kBadRequest,
                "batch_size must be in [1, " + std::to_string(options_.max_batch_size) +
                    "], sequence_length in [2, " + std::to_string(options_.max_sequence_length) +
                    "], min_demo_fraction in [0, 1]");
  }
  std::unique_lock lock(mu_);
  const bool demo_only = f >= 1.0f;
  if (demo_only && storage_->demo_count() == 0) {
    ++stats_.bad_requests;
    return fail(Status::kBadRequest, "min_demo_fraction 1 but the table holds no demonstrations");
  }
  auto admitted = [&] {
    if (closed_) return true;
    if (demo_only) return true;  // demos are always there and consume no collected data
    return storage_->size() > 0 && limiter_.CanSample(storage_->agent_size(), b);
  };
  if (!admitted()) {
    ++stats_.rate_limiter_waits;
    const auto start = Clock::now();
    const bool ok = cv_.wait_for(lock, spec.timeout, admitted);
    stats_.rate_limiter_wait_s += std::chrono::duration<double>(Clock::now() - start).count();
    if (!ok) {
      ++stats_.not_ready;
      return fail(Status::kNotReady, "not ready: " + std::to_string(storage_->agent_size()) +
                                         " agent steps, rate limiter " + limiter_.Describe());
    }
  }
  if (closed_) return fail(Status::kClosed, "table closed");
  // Bookkeeping of the admitted batch, then the copy under the shared lock only.
  const double beta = beta_(stats_.batches);
  if (!demo_only) limiter_.Sampled(b);
  stats_.total_samples += b;
  ++stats_.batches;
  std::mt19937_64 rng(rng_());
  std::shared_lock data(data_mu_);  // immediate: writers hold mu_ while they hold data_mu_
  lock.unlock();
  cv_.notify_all();
  if (sample_hook_) sample_hook_();

  const size_t demo_slots = storage_->demo_count();
  const size_t all_slots = storage_->num_slots();
  const uint32_t demo_draws =
      demo_slots == 0 ? 0 : static_cast<uint32_t>(std::ceil(static_cast<double>(f) * b));
  const double share_demo = static_cast<double>(demo_draws) / b;
  const double share_all = 1.0 - share_demo;
  const double mass_demo = selector_->Mass(0, demo_slots);
  const double mass_all = selector_->Mass(0, all_slots);
  // P_min over the mixture: the smallest demo weight and the smallest agent weight are the two
  // candidates (P is increasing in the weight within each group).
  double p_min = std::numeric_limits<double>::infinity();
  if (demo_slots > 0) {
    const double m = selector_->MinWeight(0, demo_slots);
    p_min = share_demo * m / mass_demo + share_all * m / mass_all;
  }
  if (storage_->agent_size() > 0 && share_all > 0.0) {
    const double m = selector_->MinWeight(demo_slots, all_slots);
    p_min = std::min(p_min, share_all * m / mass_all);
  }
  const uint32_t n = seq_len - 1;
  const uint32_t od = options_.obs_dim, ad = options_.act_dim;
  out->Resize(b, seq_len, od, ad, options_.store_log_probs);
  out->beta = beta;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (uint32_t i = 0; i < b; ++i) {
    const bool from_demos = i < demo_draws;
    const size_t slot = from_demos ? selector_->Sample(0, demo_slots, uniform(rng))
                                   : selector_->Sample(0, all_slots, uniform(rng));
    const uint64_t key = storage_->KeyOfSlot(slot);
    const double w = selector_->Weight(slot);
    const bool demo = storage_->IsDemoKey(key);
    const double p =
        (demo && demo_draws > 0 ? share_demo * w / mass_demo : 0.0) + share_all * w / mass_all;
    out->keys[i] = key;
    out->probabilities[i] = static_cast<float>(p);
    out->importance_weights[i] = static_cast<float>(std::pow(p / p_min, -beta));
    out->is_demo[i] = demo ? 1 : 0;
    out->policy_versions[i] = storage_->policy_version(key);
    SequenceOut seq;
    seq.observations = out->observations.data() + size_t{i} * seq_len * od;
    seq.actions = out->actions.data() + size_t{i} * n * ad;
    seq.rewards = out->rewards.data() + size_t{i} * n;
    seq.dense_rewards = out->dense_rewards.data() + size_t{i} * n;
    seq.log_probs =
        options_.store_log_probs ? out->behaviour_log_probs.data() + size_t{i} * n : nullptr;
    seq.flags = out->step_flags.data() + size_t{i} * n;
    out->lengths[i] = static_cast<uint32_t>(storage_->ReadSequence(key, n, seq));
  }
  return Status::kOk;
}

UpdateResult Table::UpdatePriorities(std::span<const uint64_t> keys,
                                     std::span<const float> priorities) {
  UpdateResult r;
  std::lock_guard lock(mu_);
  std::lock_guard data(data_mu_);  // keys are checked against the rows under the same lock
  const size_t k = std::min(keys.size(), priorities.size());
  r.invalid += std::max(keys.size(), priorities.size()) - k;  // unmatched tail
  for (size_t i = 0; i < k; ++i) {
    const uint64_t key = keys[i];
    const double p = priorities[i];
    if (!std::isfinite(p) || p < 0.0 || p > options_.max_priority || key >= storage_->next_key()) {
      ++r.invalid;
      continue;
    }
    if (!storage_->Contains(key)) {
      ++r.evicted;
      continue;
    }
    const size_t slot = storage_->SlotOf(key);
    selector_->Update(slot, PriorityFor(key, p));
    if (tracking_ && !dirty_[slot]) {
      dirty_[slot] = 1;
      dirty_slots_.push_back(slot);
    }
    max_priority_ = std::max(max_priority_, p);
    ++r.applied;
  }
  stats_.priority_updates += r.applied;
  stats_.evicted_key_updates += r.evicted;
  stats_.invalid_priority_updates += r.invalid;
  return r;
}

void Table::Close() {
  {
    std::lock_guard lock(mu_);
    closed_ = true;
  }
  cv_.notify_all();
}

TableStats Table::StatsLocked() const {
  TableStats s = stats_;
  s.size = storage_->size();
  s.demo_count = storage_->demo_count();
  s.weight_mean = s.size > 0 ? selector_->Mass(0, storage_->num_slots()) / s.size : 0.0;
  s.demo_weight_sum = s.demo_count > 0 ? selector_->Mass(0, s.demo_count) : 0.0;
  s.priority_max = max_priority_;
  s.beta = beta_(stats_.batches);
  s.rate_limiter_diff = limiter_.diff();
  s.limiter_inserts = limiter_.inserts();
  s.limiter_samples = limiter_.samples();
  s.peer_inserts = limiter_.peer_inserts();
  s.peer_samples = limiter_.peer_samples();
  return s;
}

void Table::AddLostToRestarts(uint64_t steps) {
  std::lock_guard lock(mu_);
  stats_.lost_to_restarts += steps;
}

TableStats Table::Stats() const {
  std::lock_guard lock(mu_);
  return StatsLocked();
}

Table::LimiterCounts Table::OwnLimiterCounts() const {
  std::lock_guard lock(mu_);
  return {limiter_.inserts(), limiter_.samples(), waiting_inserts_};
}

void Table::SetPeerCounts(LimiterCounts peers, bool defer_inserts, bool peers_known) {
  {
    std::lock_guard lock(mu_);
    const bool newly_known = peers_known && !limiter_.peers_known();  // known stays known
    if (peers.inserts == limiter_.peer_inserts() && peers.samples == limiter_.peer_samples() &&
        defer_inserts == defer_inserts_ && !newly_known)
      return;
    limiter_.SetPeerCounts(peers.inserts, peers.samples);
    if (peers_known) limiter_.SetPeersKnown();
    defer_inserts_ = defer_inserts;
  }
  cv_.notify_all();
}

TableState Table::Checkpoint() const {
  TableState state;
  std::unique_lock lock(mu_);
  // Counters first, under mu_ (the rows cannot change while it is held), then the rows under the
  // shared lock alone, so that samples go on during the copy.
  state.max_priority = max_priority_;
  state.limiter_inserts = limiter_.inserts();
  state.limiter_samples = limiter_.samples();
  state.limiter_deletes = limiter_.deletes();
  state.stats = StatsLocked();
  std::shared_lock data(data_mu_);
  lock.unlock();
  state.options = options_;
  state.storage = storage_->Snapshot();
  state.weights.reserve(storage_->size());
  for (uint64_t k = 0; k < storage_->demo_count(); ++k) {
    state.weights.push_back(static_cast<float>(selector_->Weight(storage_->SlotOf(k))));
  }
  for (uint64_t k = storage_->oldest_key(); k < storage_->next_key(); ++k) {
    state.weights.push_back(static_cast<float>(selector_->Weight(storage_->SlotOf(k))));
  }
  return state;
}

TableChanges Table::Changes(bool full) {
  TableChanges c;
  std::unique_lock lock(mu_);
  full = full || !tracking_;
  c.full = full;
  const StepStorage& st = *storage_;
  const uint64_t first = full ? st.oldest_key() : std::max(changes_from_, st.oldest_key());
  c.first_key = first;
  c.head.options = options_;
  c.head.max_priority = max_priority_;
  c.head.limiter_inserts = limiter_.inserts();
  c.head.limiter_samples = limiter_.samples();
  c.head.limiter_deletes = limiter_.deletes();
  c.head.stats = StatsLocked();
  // Take this interval's tracking and start the next one (both under mu_, which every change
  // holds); the rows are then copied under the shared lock alone, in parallel with samples.
  std::vector<size_t> dirty_slots;
  dirty_slots.swap(dirty_slots_);
  std::vector<uint64_t> link_owners, link_successors;
  link_owners.swap(link_owners_);
  link_successors.swap(link_successors_);
  if (!tracking_) dirty_.assign(st.num_slots(), 0);
  for (size_t slot : dirty_slots) dirty_[slot] = 0;
  tracking_ = true;
  changes_from_ = st.next_key();
  std::shared_lock data(data_mu_);
  lock.unlock();

  c.head.storage = st.SnapshotFrom(first, /*with_demos=*/false);
  c.head.weights.reserve(static_cast<size_t>(st.next_key() - first));
  for (uint64_t k = first; k < st.next_key(); ++k) {
    c.head.weights.push_back(static_cast<float>(selector_->Weight(st.SlotOf(k))));
  }
  if (full) c.demos = st.SnapshotFrom(st.next_key(), /*with_demos=*/true);
  c.demo_weights.reserve(static_cast<size_t>(st.demo_count()));
  for (uint64_t k = 0; k < st.demo_count(); ++k) {
    c.demo_weights.push_back(static_cast<float>(selector_->Weight(st.SlotOf(k))));
  }
  if (!full) {
    for (size_t slot : dirty_slots) {
      if (slot < st.demo_count()) continue;     // demo weights go out whole
      const uint64_t key = st.KeyOfSlot(slot);  // the slot's key now (it may have been reused)
      if (key < first && st.Contains(key)) {
        c.updated_keys.push_back(key);
        c.updated_weights.push_back(static_cast<float>(selector_->Weight(slot)));
      }
    }
    for (size_t i = 0; i < link_owners.size(); ++i) {
      if (st.Contains(link_owners[i])) {
        c.link_owners.push_back(link_owners[i]);
        c.link_successors.push_back(link_successors[i]);
      }
    }
  }
  return c;
}

void Table::Restore(const TableState& state) {
  const StorageSnapshot& s = state.storage;
  auto storage = std::make_unique<StepStorage>(LayoutFor(options_, s.demo_count));
  storage->Restore(s);
  if (state.weights.size() != storage->size()) {
    throw Error(ErrorCode::kCorrupt,
                "replay table '" + options_.name + "' checkpoint: one weight per step expected");
  }
  auto selector = MakeSelector(storage->num_slots());
  // Weights are p^α of the checkpoint's α; re-express them for this table's α.
  const bool prioritized = options_.selector == "prioritized";
  const double exponent =
      (prioritized && state.options.selector == "prioritized" && state.options.alpha > 0.0)
          ? options_.alpha / state.options.alpha
          : 1.0;
  size_t i = 0;
  auto put = [&](uint64_t key) {
    const double w = state.weights[i++];
    if (!std::isfinite(w) || w <= 0.0) {
      throw Error(ErrorCode::kCorrupt,
                  "replay table '" + options_.name + "' checkpoint: non-positive selection weight");
    }
    // The selector takes priorities: invert its ^α (exact up to float rounding).
    const double as_weight = std::pow(w, exponent);
    const double priority =
        prioritized && options_.alpha > 0.0 ? std::pow(as_weight, 1.0 / options_.alpha) : 1.0;
    selector->Insert(storage->SlotOf(key), priority);
  };
  for (uint64_t k = 0; k < storage->demo_count(); ++k) put(k);
  for (uint64_t k = storage->oldest_key(); k < storage->next_key(); ++k) put(k);

  std::lock_guard lock(mu_);
  std::lock_guard data(data_mu_);
  storage_ = std::move(storage);
  selector_ = std::move(selector);
  tracking_ = false;  // the next Changes() is a full one
  dirty_.clear();
  dirty_slots_.clear();
  link_owners_.clear();
  link_successors_.clear();
  max_priority_ = state.max_priority > 0.0 ? state.max_priority : options_.initial_priority;
  limiter_.SetCounts(state.limiter_inserts, state.limiter_samples, state.limiter_deletes);
  const TableStats old = state.stats;
  stats_ = old;
  stats_.name = options_.name;
  stats_.capacity = options_.capacity;
  cv_.notify_all();
}

}  // namespace apprentice::replay
