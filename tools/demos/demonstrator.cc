#include "tools/demos/demonstrator.h"

#include <algorithm>
#include <random>

#include "core/common/error.h"

namespace apprentice::demo_tools {
namespace {

// Cuts the rows of an unfinished episode off the end of data.
void DropRowsFrom(demos::DemoDataset& data, size_t row) {
  data.observations.resize(row * static_cast<size_t>(data.obs_dim));
  data.actions.resize(row * static_cast<size_t>(data.act_dim));
  data.rewards.resize(row);
  data.dense_rewards.resize(row);
  data.terminals.resize(row);
  data.timeouts.resize(row);
  data.next_observations.resize(row * static_cast<size_t>(data.obs_dim));
}

}  // namespace

demos::DemoDataset Record(envs::Env& env, Demonstrator& demonstrator, const RecordOptions& options,
                          const std::string& source, std::vector<EpisodeSummary>* summaries) {
  if (options.episodes <= 0)
    throw Error(ErrorCode::kInvalidArgument, "record: episodes must be positive");
  if (options.action_noise < 0)
    throw Error(ErrorCode::kInvalidArgument, "record: action noise must be >= 0");
  const envs::EnvSpec& spec = env.spec();
  demos::DemoDataset data;
  data.task = spec.name;
  data.source = source;
  data.obs_dim = spec.obs_dim;
  data.act_dim = spec.act_dim;
  std::vector<float> obs(spec.obs_dim), next(spec.obs_dim), action(spec.act_dim);
  std::mt19937_64 noise_rng(options.seed * 0x9E3779B97F4A7C15ULL + 17);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int episode = 0; episode < options.episodes; ++episode) {
    env.Reset(options.seed + static_cast<uint64_t>(episode), obs);
    demonstrator.BeginEpisode(env, obs);
    EpisodeSummary summary;
    const size_t first_row = data.size();
    for (;;) {
      if (options.stop_requested && options.stop_requested()) {
        DropRowsFrom(data, first_row);
        return data;
      }
      demonstrator.Act(env, obs, action);
      for (int i = 0; i < spec.act_dim; ++i) {
        const double half = 0.5 * (spec.act_high[i] - spec.act_low[i]);
        double a = action[i];
        if (options.action_noise > 0) a += options.action_noise * half * normal(noise_rng);
        a = std::clamp(a, static_cast<double>(spec.act_low[i]), static_cast<double>(spec.act_high[i]));
        if (spec.discrete) {
          a = envs::DiscreteToContinuous(envs::ContinuousToDiscrete(static_cast<float>(a), spec.num_actions),
                                         spec.num_actions);
        }
        action[i] = static_cast<float>(a);
      }
      const envs::StepResult r = env.Step(action, next);
      ++summary.steps;
      summary.dense_return += r.dense_reward;
      summary.sparse_return += r.reward;
      summary.success = summary.success || r.success;
      const bool cut = options.truncate_steps > 0 && summary.steps >= options.truncate_steps;
      data.observations.insert(data.observations.end(), obs.begin(), obs.end());
      data.actions.insert(data.actions.end(), action.begin(), action.end());
      data.rewards.push_back(static_cast<float>(r.reward));
      data.dense_rewards.push_back(static_cast<float>(r.dense_reward));
      data.terminals.push_back(r.terminated ? 1 : 0);
      data.timeouts.push_back(!r.terminated && (r.truncated || cut) ? 1 : 0);
      data.next_observations.insert(data.next_observations.end(), next.begin(), next.end());
      obs.swap(next);
      if (r.terminated || r.truncated || cut) {
        summary.terminated = r.terminated;
        summary.truncated = !r.terminated;
        break;
      }
    }
    data.episode_returns.push_back(summary.dense_return);
    if (summaries) summaries->push_back(summary);
    if (options.on_episode) options.on_episode(episode, summary);
  }
  return data;
}

std::vector<EpisodeSummary> Summarise(const demos::DemoDataset& data) {
  std::vector<EpisodeSummary> out;
  const bool dense = !data.dense_rewards.empty();
  for (const demos::Episode& e : data.Episodes()) {
    EpisodeSummary s;
    s.steps = static_cast<int>(e.length());
    for (size_t row = e.begin; row < e.end; ++row) {
      s.sparse_return += data.rewards[row];
      s.dense_return += dense ? data.dense_rewards[row] : data.rewards[row];
    }
    s.terminated = e.terminated;
    s.truncated = e.truncated;
    out.push_back(s);
  }
  return out;
}

}  // namespace apprentice::demo_tools
