#include "core/envs/batched_env.h"

#include <algorithm>
#include <string>
#include <utility>

#include "core/common/error.h"
#include "core/envs/random.h"
#include "core/envs/registry.h"

namespace apprentice::envs {

BatchedEnv::BatchedEnv(const Env& prototype, int num_envs, int num_threads) {
  if (num_envs < 1) throw Error(ErrorCode::kInvalidArgument, "BatchedEnv needs at least one env");
  envs_.reserve(num_envs);
  for (int i = 0; i < num_envs; ++i) envs_.push_back(prototype.Clone());
  const EnvSpec& s = spec();
  observations_.assign(static_cast<size_t>(num_envs) * s.obs_dim, 0.0f);
  final_observations_.assign(observations_.size(), 0.0f);
  results_.assign(num_envs, StepResult{});
  episodes_.assign(num_envs, 0);
  const int threads = std::clamp(num_threads, 1, num_envs);
  errors_.assign(threads, nullptr);
  chunks_ = threads;
  for (int w = 1; w < threads; ++w) workers_.emplace_back([this, w] { WorkerLoop(w); });
}

BatchedEnv::BatchedEnv(std::string_view task, const Config& config, int num_envs, int num_threads)
    : BatchedEnv(*MakeEnv(task, config), num_envs, num_threads) {}

BatchedEnv::~BatchedEnv() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : workers_) t.join();
}

uint64_t BatchedEnv::EpisodeSeed(uint64_t seed, int env_index, uint64_t episode) {
  return MixSeed(MixSeed(seed, static_cast<uint64_t>(env_index)), episode);
}

void BatchedEnv::Reset(uint64_t seed) {
  seed_ = seed;
  const int obs_dim = spec().obs_dim;
  for (int i = 0; i < size(); ++i) {
    episodes_[i] = 0;
    results_[i] = StepResult{};
    envs_[i]->Reset(
        EpisodeSeed(seed_, i, 0),
        std::span<float>(observations_).subspan(static_cast<size_t>(i) * obs_dim, obs_dim));
  }
}

void BatchedEnv::Step(std::span<const float> actions) {
  const size_t expected = static_cast<size_t>(size()) * spec().act_dim;
  if (actions.size() != expected) {
    throw Error(ErrorCode::kInvalidArgument, "BatchedEnv::Step needs " + std::to_string(expected) +
                                                 " actions, got " + std::to_string(actions.size()));
  }
  actions_ = actions;
  if (workers_.empty()) {
    StepRange(0, size());
  } else {
    RunParallel();
  }
}

void BatchedEnv::StepRange(int begin, int end) {
  const size_t obs_dim = spec().obs_dim;
  const size_t act_dim = spec().act_dim;
  for (int i = begin; i < end; ++i) {
    std::span<float> obs = std::span<float>(observations_).subspan(i * obs_dim, obs_dim);
    StepResult& r = results_[i];
    r = envs_[i]->Step(actions_.subspan(i * act_dim, act_dim), obs);
    if (r.terminated || r.truncated) {
      std::copy(obs.begin(), obs.end(), final_observations_.begin() + i * obs_dim);
      envs_[i]->Reset(EpisodeSeed(seed_, i, ++episodes_[i]), obs);
    }
  }
}

void BatchedEnv::RunParallel() {
  const int chunks = chunks_;
  {
    std::lock_guard lock(mutex_);
    pending_ = chunks - 1;
    ++generation_;
  }
  start_.notify_all();
  try {
    StepRange(0, size() / chunks);
  } catch (...) {
    errors_[0] = std::current_exception();
  }
  {
    std::unique_lock lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
  }
  for (std::exception_ptr& error : errors_) {
    if (error) std::rethrow_exception(std::exchange(error, nullptr));
  }
}

void BatchedEnv::WorkerLoop(int worker) {
  const int chunks = chunks_;
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    const int n = size();
    try {
      StepRange(n * worker / chunks, n * (worker + 1) / chunks);
    } catch (...) {
      errors_[worker] = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
}

}  // namespace apprentice::envs
