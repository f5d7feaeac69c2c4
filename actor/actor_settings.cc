#include "actor/actor_settings.h"

#include <cmath>

#include "core/common/error.h"

namespace apprentice::actor {
namespace {

[[noreturn]] void Bad(const Config& c, const std::string& key, const std::string& what) {
  throw Error(ErrorCode::kConfig, c.source() + ": field '" + key + "': " + what);
}

}  // namespace

ActorSettings ReadActorSettings(const Config& c) {
  ActorSettings s;
  s.task = c.Get<std::string>("task.name");
  s.task_config = c.Section("task");
  s.seed = c.Get<uint64_t>("run.seed", 1);
  s.num_envs = c.Get<int>("actor.envs", 8);
  if (s.num_envs < 1 || s.num_envs > 4096) Bad(c, "actor.envs", "must be in [1, 4096]");
  s.threads = c.Get<int>("actor.threads", 1);
  if (s.threads < 1 || s.threads > 256) Bad(c, "actor.threads", "must be in [1, 256]");
  s.chunk_length = c.Get<int>("actor.chunk_length", 32);
  if (s.chunk_length < 1 || s.chunk_length > 4096) Bad(c, "actor.chunk_length", "must be in [1, 4096]");
  const auto initial = c.Get<std::string>("actor.initial", "random");
  if (initial == "random") s.initial = InitialBehaviour::kRandom;
  else if (initial == "initial") s.initial = InitialBehaviour::kInitialWeights;
  else Bad(c, "actor.initial", "expected random or initial, got '" + initial + "'");
  const auto noise = c.Get<std::string>("actor.noise.type", "gaussian");
  if (noise == "gaussian") s.noise = NoiseType::kGaussian;
  else if (noise == "ou") s.noise = NoiseType::kOrnsteinUhlenbeck;
  else if (noise == "none") s.noise = NoiseType::kNone;
  else Bad(c, "actor.noise.type", "expected gaussian, ou or none, got '" + noise + "'");
  s.noise_scale = c.Get<double>("actor.noise.scale", 0.1);
  if (!(s.noise_scale >= 0)) Bad(c, "actor.noise.scale", "must be >= 0");
  s.noise_spread = c.Get<double>("actor.noise.spread", 1.0);
  if (!(s.noise_spread >= 1)) Bad(c, "actor.noise.spread", "must be >= 1");
  s.ou_theta = c.Get<double>("actor.noise.ou_theta", 0.15);
  s.publish_timeout_s = c.Get<double>("actor.publish_timeout_s", 30.0);
  if (!(s.publish_timeout_s > 0)) Bad(c, "actor.publish_timeout_s", "must be > 0");
  s.publish_backlog = c.Get<int>("actor.publish_backlog", s.publish_backlog);
  if (s.publish_backlog < 1) Bad(c, "actor.publish_backlog", "must be >= 1");
  s.wait_for_replay_s = c.Get<double>("actor.wait_for_replay_s", s.wait_for_replay_s);
  if (!(s.wait_for_replay_s >= 0)) Bad(c, "actor.wait_for_replay_s", "must be >= 0");
  s.stats_period_s = c.Get<double>("actor.stats_period_s", 1.0);
  if (!(s.stats_period_s > 0)) Bad(c, "actor.stats_period_s", "must be > 0");
  s.eval_episodes = c.Get<int>("evaluator.episodes", 5);
  if (s.eval_episodes < 1) Bad(c, "evaluator.episodes", "must be >= 1");
  s.eval_seed = c.Get<uint64_t>("evaluator.seed", 12345);
  return s;
}

double NoiseScaleForActor(double scale, double spread, int index, int count) {
  if (count <= 1) return scale;
  return scale * std::pow(spread, -static_cast<double>(index) / (count - 1));
}

}  // namespace apprentice::actor
