#include "core/discriminator/settings.h"

#include <cmath>

#include "core/common/error.h"
#include "core/envs/registry.h"
#include "core/shaping/discriminator_model.h"

namespace apprentice::discriminator {
namespace {

[[noreturn]] void Bad(const Config& c, const std::string& key, const std::string& what) {
  throw Error(ErrorCode::kConfig, c.source() + ": field 'discriminator." + key + "': " + what);
}

std::string DefaultCheckpoint(const Config& config) {
  const std::string run = config.Get<std::string>("run.name", "run");
  const std::string dir = config.Get<std::string>("run.dir", "runs/" + run);
  return dir + "/checkpoints/discriminator.ckpt";
}

}  // namespace

DiscriminatorSettings ReadDiscriminatorSettings(const Config& config) {
  DiscriminatorSettings s;
  s.task = config.Get<std::string>("task.name");
  s.task_config = config.Section("task");
  const Config d = config.Section("discriminator");
  s.demos_path = d.Get<std::string>("demos", config.Get<std::string>("demos.path", ""),
                                    {"demonstrations (default: demos.path)"});
  s.demo_episodes =
      d.Get<int>("demo_episodes", config.Get<int>("demos.episodes", s.demo_episodes),
                 {"use only the first N episodes (default: demos.episodes; 0: all)", 0});
  s.learning_rate = d.Get<float>("learning_rate", s.learning_rate, {"Adam learning rate of D"});
  s.weight_decay = d.Get<float>("weight_decay", s.weight_decay, {"L2 weight on D", 0});
  s.entropy_weight =
      d.Get<float>("entropy_weight", s.entropy_weight,
                   {"entropy bonus on D's output (regularises the discriminator)", 0});
  s.grad_clip = d.Get<float>("grad_clip", s.grad_clip, {"gradient-norm clip (0: off)", 0});
  s.batch_size = d.Get<int>("batch_size", s.batch_size, {"pairs per side per update", 1, 65536});
  s.window_steps =
      d.Get<int>("window_steps", s.window_steps, {"newest policy steps kept for training", 1});
  s.round_steps =
      d.Get<int>("round_steps", s.round_steps, {"new policy steps between training rounds", 1});
  s.updates_per_round =
      d.Get<int>("updates_per_round", s.updates_per_round, {"updates per round", 1});
  s.min_policy_steps = d.Get<int>("min_policy_steps", s.min_policy_steps,
                                  {"policy steps needed before the first round", 1});
  s.normalise_input = d.Get<bool>("normalise_input", s.normalise_input,
                                  {"normalise (s, a) with the demonstrations' statistics"});
  s.use_evaluation_chunks = d.Get<bool>("use_evaluation_chunks", s.use_evaluation_chunks,
                                        {"train on the evaluator's episodes too"});
  s.min_policy_version = d.Get<uint64_t>("min_policy_version", s.min_policy_version,
                                         {"ignore chunks of policies older than this version"});
  s.stats_period_s =
      d.Get<double>("stats_period_s", s.stats_period_s, {"DiscriminatorStats period (s)"});
  s.checkpoint_path =
      d.Get<std::string>("checkpoint.path", DefaultCheckpoint(config),
                         {"checkpoint (default <run.dir>/checkpoints/discriminator.ckpt)"});
  s.checkpoint_every_s =
      d.Get<double>("checkpoint.every_s", s.checkpoint_every_s,
                    {"seconds between checkpoints (<= 0: signal, command and exit only)"});
  s.max_updates =
      d.Get<uint64_t>("max_updates", s.max_updates, {"stop after this many updates (0: never)"});
  s.seed =
      d.Get<uint64_t>("seed", config.Get<uint64_t>("run.seed", 1), {"seed (default: run.seed)"});
  s.shaping = shaping::ReadShapingSettingsFor(config);

  if (s.demos_path.empty())
    Bad(d, "demos", "no demonstrations: set demos.path (or discriminator.demos)");
  if (!(s.learning_rate > 0) || !std::isfinite(s.learning_rate))
    Bad(d, "learning_rate", "must be > 0");
  if (!(s.weight_decay >= 0)) Bad(d, "weight_decay", "must be >= 0");
  if (!(s.entropy_weight >= 0)) Bad(d, "entropy_weight", "must be >= 0");
  if (!(s.grad_clip >= 0)) Bad(d, "grad_clip", "must be >= 0");
  if (s.batch_size < 1 || s.batch_size > 65536) Bad(d, "batch_size", "must be in 1..65536");
  if (s.window_steps < 1) Bad(d, "window_steps", "must be >= 1");
  if (s.round_steps < 1) Bad(d, "round_steps", "must be >= 1");
  if (s.updates_per_round < 1) Bad(d, "updates_per_round", "must be >= 1");
  if (s.min_policy_steps < 1 || s.min_policy_steps > s.window_steps)
    Bad(d, "min_policy_steps", "must be in 1..window_steps");
  if (!(s.stats_period_s > 0)) Bad(d, "stats_period_s", "must be > 0");
  if (s.demo_episodes < 0) Bad(d, "demo_episodes", "must be >= 0");
  const auto env = envs::MakeEnv(s.task, s.task_config);
  s.spec = shaping::ReadDiscriminatorSpec(config, env->spec());
  return s;
}

}  // namespace apprentice::discriminator
