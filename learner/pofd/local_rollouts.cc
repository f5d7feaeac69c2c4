#include "learner/pofd/local_rollouts.h"

#include "core/envs/registry.h"
#include "core/nets/serialisation.h"

namespace apprentice::learner::pofd {

LocalRollouts::LocalRollouts(const std::string& task, const Config& task_config,
                             const policy::PolicyConfig& policy, int num_envs, uint64_t seed)
    : task_(task),
      task_config_(task_config),
      envs_(task, task_config, num_envs, 1),
      acting_(policy, seed),
      rng_(seed * 1000003ULL + 7),
      dense_(static_cast<size_t>(num_envs), 0.0),
      sparse_(static_cast<size_t>(num_envs), 0.0),
      first_(static_cast<size_t>(num_envs), true),
      episode_(static_cast<size_t>(num_envs), 0) {
  envs_.Reset(seed);
}

void LocalRollouts::Load(const OnPolicyAgent& agent) {
  const nets::FlatWeights w = nets::ExportWeights(agent.policy().parameters());
  const nets::NormaliserState state = agent.normaliser().state();
  acting_.Load(w.layout, w.layout_hash, w.values, agent.normalises() ? &state : nullptr);
}

void LocalRollouts::Collect(const OnPolicyAgent& agent, uint64_t version, int steps,
                            RolloutBatch& batch) {
  Load(agent);
  const auto& spec = envs_.spec();
  const int k = envs_.size(), n = spec.obs_dim, m = spec.act_dim;
  const int t_max = (steps + k - 1) / k;
  struct Chunk {
    std::vector<float> obs, act, rew, dense, logp, boundary_next;
    std::vector<uint8_t> flags;
    std::vector<uint32_t> boundaries;
    uint64_t episode = 0;
  };
  std::vector<Chunk> chunks(static_cast<size_t>(k));
  for (int e = 0; e < k; ++e) chunks[e].episode = episode_[e];
  std::vector<float> obs(static_cast<size_t>(k) * n), actions(static_cast<size_t>(k) * m), logp(k);
  for (int t = 0; t < t_max; ++t) {
    const auto cur = envs_.observations();
    std::copy(cur.begin(), cur.end(), obs.begin());
    acting_.Act(obs, k, /*deterministic=*/false, rng_, actions, logp);
    envs_.Step(actions);
    env_steps_ += static_cast<uint64_t>(k);
    const auto results = envs_.results();
    const auto next = envs_.observations();
    const auto finals = envs_.final_observations();
    for (int e = 0; e < k; ++e) {
      Chunk& c = chunks[e];
      const auto& r = results[e];
      const bool ended = r.terminated || r.truncated;
      c.obs.insert(c.obs.end(), obs.begin() + size_t(e) * n, obs.begin() + size_t(e + 1) * n);
      c.act.insert(c.act.end(), actions.begin() + size_t(e) * m,
                   actions.begin() + size_t(e + 1) * m);
      c.rew.push_back(static_cast<float>(r.reward));
      c.dense.push_back(static_cast<float>(r.dense_reward));
      c.logp.push_back(logp[e]);
      c.flags.push_back(static_cast<uint8_t>((first_[e] ? replay::step_flags::kFirst : 0) |
                                             (r.terminated ? replay::step_flags::kTerminated : 0) |
                                             (r.truncated ? replay::step_flags::kTruncated : 0)));
      dense_[e] += r.dense_reward;
      sparse_[e] += r.reward;
      first_[e] = ended;
      if (ended || t + 1 == t_max) {
        c.boundaries.push_back(static_cast<uint32_t>(t));
        const auto src = ended ? finals : next;
        c.boundary_next.insert(c.boundary_next.end(), src.begin() + size_t(e) * n,
                               src.begin() + size_t(e + 1) * n);
      }
      if (ended) {
        ++stats_.episodes;
        stats_.dense_return_sum += dense_[e];
        stats_.sparse_return_sum += sparse_[e];
        dense_[e] = sparse_[e] = 0.0;
        ++episode_[e];
      }
    }
  }
  for (int e = 0; e < k; ++e) {
    const Chunk& c = chunks[e];
    replay::ChunkView v;
    v.sender_id = "local";
    v.env_index = static_cast<uint32_t>(e);
    v.episode_id = c.episode;
    v.policy_version = version;
    v.obs_dim = static_cast<uint32_t>(n);
    v.act_dim = static_cast<uint32_t>(m);
    v.num_steps = static_cast<uint32_t>(t_max);
    v.observations = c.obs;
    v.actions = c.act;
    v.rewards = c.rew;
    v.dense_rewards = c.dense;
    v.behaviour_log_probs = c.logp;
    v.step_flags = c.flags;
    v.boundary_steps = c.boundaries;
    v.boundary_next_observations = c.boundary_next;
    batch.Append(v);
  }
}

double LocalRollouts::Evaluate(const OnPolicyAgent& agent, int episodes, uint64_t seed) {
  Load(agent);
  auto env = envs::MakeEnv(task_, task_config_);
  const auto& spec = env->spec();
  std::vector<float> obs(spec.obs_dim), act(spec.act_dim);
  std::vector<float> none;
  double total = 0;
  for (int i = 0; i < episodes; ++i) {
    env->Reset(seed + static_cast<uint64_t>(i), obs);
    double ret = 0;
    for (;;) {
      acting_.Act(obs, 1, /*deterministic=*/true, rng_, act, none);
      const envs::StepResult r = env->Step(act, obs);
      ret += r.dense_reward;
      if (r.terminated || r.truncated) break;
    }
    total += ret;
  }
  return episodes > 0 ? total / episodes : 0.0;
}

EpisodeStats LocalRollouts::TakeStats() {
  EpisodeStats s = stats_;
  stats_ = EpisodeStats{};
  return s;
}

}  // namespace apprentice::learner::pofd
