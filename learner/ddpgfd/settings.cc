#include "learner/ddpgfd/settings.h"

#include "core/common/error.h"
#include "learner/checkpoint_file.h"

namespace apprentice::learner::ddpgfd {
namespace {

[[noreturn]] void Bad(const Config& c, const std::string& key, const std::string& what) {
  throw Error(ErrorCode::kConfig, c.source() + ": field 'learner." + key + "': " + what);
}

// The presets. DDPG: no demos, 1-step, uniform table, no priorities. TD3: DDPG plus clipped
// double-Q, target smoothing and delayed actor updates. DDPGfD: n-step, PER, demo pretraining.
DdpgfdSettings Preset(const std::string& algorithm) {
  DdpgfdSettings s;
  s.algorithm = algorithm;
  if (algorithm == "ddpg" || algorithm == "td3") {
    s.n_step = 1;
    s.lambda_n = 0.0f;
    s.table = "uniform";
    s.send_priorities = false;
    s.critic_l2 = 0.0f;
  }
  if (algorithm == "td3") {
    s.td3.twin_critics = true;
    s.td3.target_noise = 0.2f;
    s.td3.noise_clip = 0.5f;
    s.td3.policy_delay = 2;
    s.actor_lr = 1e-3f;
  }
  if (algorithm == "ddpgfd") {
    s.pretrain_steps = 2000;
    s.pretrain_actor = true;
  }
  return s;
}

// The names this reader has presets for (the algorithm table lists them too).
bool HasPreset(const std::string& algorithm) {
  return algorithm == "ddpgfd" || algorithm == "ddpg" || algorithm == "td3";
}

}  // namespace

DdpgfdSettings ReadDdpgfdSettings(const Config& config) {
  const std::string algorithm = config.Get<std::string>("algorithm");
  if (!HasPreset(algorithm))
    throw Error(ErrorCode::kConfig, config.source() + ": field 'algorithm': '" + algorithm +
                                        "' is not one of ddpgfd, ddpg, td3");
  DdpgfdSettings s = Preset(algorithm);
  const Config l = config.Section("learner");
  s.batch_size = l.Get<uint32_t>("batch_size", s.batch_size, {"sequences per batch", 1, 16384});
  s.n_step = l.Get<uint32_t>(
      "n_step", s.n_step,
      {"n of the n-step return (requests ask for n + 1 rows); ddpgfd 10, ddpg/td3 1", 1, 1000});
  s.gamma = l.Get<float>("gamma", s.gamma, {"discount", 0, 1});
  s.lambda_n = l.Get<float>("lambda_n", s.lambda_n,
                            {"λ1 of DDPGfD: weight of the n-step loss (ddpgfd 1, ddpg/td3 0)", 0});
  s.critic_l2 =
      l.Get<float>("critic_l2", s.critic_l2,
                   {"λ2 of DDPGfD: L2 weight on the critic (ddpgfd 1e-5, ddpg/td3 0)", 0});
  s.actor_l2 = l.Get<float>("actor_l2", s.actor_l2, {"L2 weight on the actor", 0});
  s.lambda_grad =
      l.Get<float>("lambda_grad", s.lambda_grad, {"λ3: weight of |∇_a Q|² in the priority", 0});
  s.priority_epsilon =
      l.Get<float>("priority_epsilon", s.priority_epsilon, {"ε added to every priority", 0});
  s.critic_lr = l.Get<float>("critic_lr", s.critic_lr, {"Adam learning rate of the critic"});
  s.actor_lr = l.Get<float>("actor_lr", s.actor_lr, {"Adam learning rate of the actor (td3 1e-3)"});
  s.tau = l.Get<float>("tau", s.tau, {"Polyak rate of the target networks", 0, 1});
  s.grad_clip =
      l.Get<float>("grad_clip", s.grad_clip, {"gradient-norm clip per network (0: off)", 0});
  s.critic_hidden = l.Get<std::vector<int>>("critic.hidden", s.critic_hidden,
                                            {"critic MLP widths (the policy is policy.*)"});
  const std::string act =
      l.Get<std::string>("critic.activation", "relu", {"critic hidden activation"});
  try {
    s.critic_activation = nets::ParseActivation(act);
  } catch (const Error& e) {
    Bad(l, "critic.activation", e.what());
  }
  s.use_importance_weights =
      l.Get<bool>("importance_weights", s.use_importance_weights,
                  {"weight the critic loss by the replay's importance weights"});
  s.table = l.Get<std::string>("table", s.table, {"replay table to sample: prioritized | uniform"});
  s.send_priorities =
      l.Get<bool>("send_priorities", s.table == "prioritized" && s.send_priorities,
                  {"send PriorityUpdate after each batch (default: table is prioritized)"});
  s.min_demo_fraction = l.Get<float>("min_demo_fraction", s.min_demo_fraction,
                                     {"share of each batch drawn from demonstrations", 0, 1});
  s.pretrain_steps = l.Get<uint64_t>("pretrain.steps", s.pretrain_steps,
                                     {"demo-only updates before training (ddpgfd 2000)"});
  s.pretrain_actor = l.Get<bool>("pretrain.actor", s.pretrain_actor,
                                 {"pretrain the actor too (else the critic only)"});
  s.critic_warmup = l.Get<uint64_t>(
      "pretrain.critic_warmup", s.critic_warmup,
      {"training updates after pretraining that step the critic only, on the replay's mixed "
       "batches, so the actor starts against a critic that has seen the agent's own failures"});
  s.bc_weight =
      l.Get<float>("bc.weight", s.bc_weight,
                   {"λ_BC: behaviour-cloning loss weight on demo samples (Nair et al. 2018)", 0});
  s.q_filter =
      l.Get<bool>("bc.q_filter", s.q_filter, {"apply BC only where Q(s, a_demo) > Q(s, π(s))"});
  s.q_filter_twin_min =
      l.Get<bool>("bc.q_filter_twin_min", s.q_filter_twin_min,
                  {"with twin critics, the Q-filter judges both actions by min(Q1, Q2)"});
  s.td3.twin_critics =
      l.Get<bool>("td3.twin_critics", s.td3.twin_critics, {"clipped double-Q (td3: true)"});
  s.parallel_critics = l.Get<bool>(
      "parallel_critics", s.parallel_critics,
      {"with twin critics, critic 2's targets and step run on a second thread (the same "
       "updates; measure with scripts/bench.sh learner first)"});
  s.td3.target_noise =
      l.Get<float>("td3.target_noise", s.td3.target_noise,
                   {"target smoothing σ, units of half the action range (td3: 0.2)", 0});
  s.td3.noise_clip = l.Get<float>("td3.noise_clip", s.td3.noise_clip,
                                  {"bound of the smoothing noise (same units)", 0});
  s.td3.policy_delay = l.Get<int>("td3.policy_delay", s.td3.policy_delay,
                                  {"actor and target updates every d critic updates (td3: 2)", 1});
  s.updates_per_env_step =
      l.Get<float>("updates_per_env_step", s.updates_per_env_step,
                   {"informational: warns when it disagrees with the replay's ratio", 0});
  s.publish_every = l.Get<uint64_t>("publish_every", s.publish_every,
                                    {"publish policy weights every M updates", 1});
  s.stats_period_s = l.Get<double>("stats_period_s", s.stats_period_s, {"LearnerStats period (s)"});
  s.max_updates = l.Get<uint64_t>("max_updates", s.max_updates,
                                  {"stop after this many training updates (0: never)"});
  s.request_timeout_ms =
      l.Get<uint32_t>("request_timeout_ms", s.request_timeout_ms,
                      {"how long the replay server may hold a sample request (ms)", 1});
  s.prefetch = l.Get<int>("prefetch", s.prefetch, {"outstanding sample requests", 1, 8});
  s.checkpoint_path =
      l.Get<std::string>("checkpoint.path", DefaultCheckpointPath(config, "learner"),
                         {"learner checkpoint (default <run.dir>/checkpoints/learner.ckpt)"});
  s.checkpoint_every_s =
      l.Get<double>("checkpoint.every_s", s.checkpoint_every_s,
                    {"seconds between checkpoints (<= 0: signal, command and exit only)"});
  s.seed = l.Get<uint64_t>("seed", config.Get<uint64_t>("run.seed", 1),
                           {"network initialisation and exploration seed (default: run.seed)"});
  s.shaping = shaping::ReadShapingSettingsFor(config);  // throws kConfig naming learner.shaping.*
  s.discriminator_stale_s =
      l.Get<double>("discriminator_stale_s", s.discriminator_stale_s,
                    {"no new discriminator weights for this long sets discriminator_stale (s)"});

  if (s.batch_size == 0 || s.batch_size > 16384) Bad(l, "batch_size", "must be in [1, 16384]");
  if (s.n_step == 0 || s.n_step > 1000) Bad(l, "n_step", "must be in [1, 1000]");
  if (!(s.gamma > 0.0f && s.gamma <= 1.0f)) Bad(l, "gamma", "must be in (0, 1]");
  if (s.lambda_n < 0) Bad(l, "lambda_n", "must be >= 0");
  if (s.critic_l2 < 0 || s.actor_l2 < 0) Bad(l, "critic_l2", "L2 weights must be >= 0");
  if (s.lambda_grad < 0) Bad(l, "lambda_grad", "must be >= 0");
  if (!(s.priority_epsilon > 0)) Bad(l, "priority_epsilon", "must be > 0");
  if (!(s.critic_lr > 0) || !(s.actor_lr > 0)) Bad(l, "critic_lr", "learning rates must be > 0");
  if (!(s.tau > 0 && s.tau <= 1)) Bad(l, "tau", "must be in (0, 1]");
  if (s.grad_clip < 0) Bad(l, "grad_clip", "must be >= 0");
  for (int h : s.critic_hidden)
    if (h <= 0 || h > 8192) Bad(l, "critic.hidden", "widths must be in [1, 8192]");
  if (s.table.empty() || s.table.size() > 31) Bad(l, "table", "must name a replay table");
  if (!(s.min_demo_fraction >= 0 && s.min_demo_fraction <= 1))
    Bad(l, "min_demo_fraction", "must be in [0, 1]");
  if (s.bc_weight < 0) Bad(l, "bc.weight", "must be >= 0");
  if (s.td3.target_noise < 0 || s.td3.noise_clip < 0) Bad(l, "td3.target_noise", "must be >= 0");
  if (s.td3.policy_delay < 1) Bad(l, "td3.policy_delay", "must be >= 1");
  if (s.publish_every == 0) Bad(l, "publish_every", "must be >= 1");
  if (!(s.stats_period_s > 0)) Bad(l, "stats_period_s", "must be > 0");
  if (s.prefetch < 1 || s.prefetch > 8) Bad(l, "prefetch", "must be in [1, 8]");
  if (s.request_timeout_ms == 0) Bad(l, "request_timeout_ms", "must be > 0");
  if (!(s.discriminator_stale_s > 0)) Bad(l, "discriminator_stale_s", "must be > 0");
  return s;
}

}  // namespace apprentice::learner::ddpgfd
