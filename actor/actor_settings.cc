#include "actor/actor_settings.h"

#include <cmath>

#include "core/common/error.h"
#include "core/replay/shards.h"
#include "core/runtime/config_check.h"

namespace apprentice::actor {
namespace {

[[noreturn]] void Bad(const Config& c, const std::string& key, const std::string& what) {
  throw Error(ErrorCode::kConfig, c.source() + ": field '" + key + "': " + what);
}

}  // namespace

ActorSettings ReadActorSettings(const Config& c) {
  ActorSettings s;
  s.task = c.Get<std::string>("task.name", KeyDoc{"task (core/envs/registry.h)"});
  s.task_config = c.Section("task");
  s.seed = c.Get<uint64_t>("run.seed", 1);
  s.num_envs =
      c.Get<int>("actor.envs", 8,
                 {"environments one actor steps together (one batched forward pass)", 1, 4096});
  s.threads = c.Get<int>("actor.threads", 1, {"threads stepping an actor's environments", 1, 256});
  s.chunk_length =
      c.Get<int>("actor.chunk_length", 32, {"steps per published trajectory chunk", 1, 4096});
  const auto initial = c.Get<std::string>(
      "actor.initial", "random",
      {"behaviour before the first weights: random | initial (the initial policy)"});
  if (initial == "random")
    s.initial = InitialBehaviour::kRandom;
  else if (initial == "initial")
    s.initial = InitialBehaviour::kInitialWeights;
  else
    Bad(c, "actor.initial", "expected random or initial, got '" + initial + "'");
  const auto noise = c.Get<std::string>("actor.noise.type", "gaussian",
                                        {"exploration noise: gaussian | ou | none"});
  if (noise == "gaussian")
    s.noise = NoiseType::kGaussian;
  else if (noise == "ou")
    s.noise = NoiseType::kOrnsteinUhlenbeck;
  else if (noise == "none")
    s.noise = NoiseType::kNone;
  else
    Bad(c, "actor.noise.type", "expected gaussian, ou or none, got '" + noise + "'");
  s.noise_scale = c.Get<double>("actor.noise.scale", 0.1,
                                {"noise σ in units of half the action range (actor 0)", 0});
  s.noise_spread =
      c.Get<double>("actor.noise.spread", 1.0,
                    {"actor i of N uses scale · spread^(−i/(N−1)) (Ape-X style spread)", 1});
  s.ou_theta =
      c.Get<double>("actor.noise.ou_theta", 0.15, {"Ornstein–Uhlenbeck mean reversion θ", 0});
  s.publish_timeout_s = c.Get<double>("actor.publish_timeout_s", 30.0,
                                      {"longest wait for the replay server (acknowledgements, flow "
                                       "control) before the chunks in flight are dropped (s)",
                                       1e-3});
  s.publish_backlog = c.Get<int>("actor.publish_backlog", s.publish_backlog,
                                 {"chunks in flight (not yet acknowledged by the replay server) "
                                  "before the actor stops stepping",
                                  1});
  s.wait_for_replay_s = c.Get<double>(
      "actor.wait_for_replay_s", s.wait_for_replay_s,
      {"at start, longest wait for a replay server before exit 1 (s; 0: start at once)", 0});
  s.lockstep_steps = c.Get<uint64_t>(
      "actor.lockstep_steps", 0,
      {"on-policy reproducibility: act this many steps per policy version, then wait for the next "
       "(set it to learner.batch_steps, with max_policy_lag 0 and one actor; 0: off)"});
  s.stats_period_s = c.Get<double>("actor.stats_period_s", 1.0, {"ActorStats period (s)", 1e-3});
  s.eval_episodes =
      c.Get<int>("evaluator.episodes", 5, {"episodes per evaluation (deterministic policy)", 1});
  s.eval_seed =
      c.Get<uint64_t>("evaluator.seed", 12345, {"evaluation episode j is seeded with seed + j"});
  s.eval_every_env_steps = c.Get<uint64_t>(
      "evaluator.every_env_steps", 0,
      {"evaluate at a fixed cadence: the first weights, then the first weights published at or "
       "after each multiple of this many env steps (the learner's count); 0: every new version"});
  s.learner_id = runtime::ReadDdsTrust(c).learner_id;
  s.max_weights_version_jump = c.Get<uint64_t>(
      "actor.max_weights_version_jump", s.max_weights_version_jump,
      {"weights more than this many versions ahead of the acting ones are rejected (a forged "
       "huge version would otherwise outrank the learner's for ever; 0: no bound)"});
  s.replay_shards = replay::ReadReplayShards(c);
  return s;
}

double NoiseScaleForActor(double scale, double spread, int index, int count) {
  if (count <= 1) return scale;
  return scale * std::pow(spread, -static_cast<double>(index) / (count - 1));
}

}  // namespace apprentice::actor
