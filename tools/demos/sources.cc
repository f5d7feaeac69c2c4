#include "tools/demos/sources.h"

#include "core/common/error.h"
#include "core/envs/insertion.h"
#include "tools/demos/balance_lqr.h"
#include "tools/demos/classic.h"
#include "tools/demos/insertion_script.h"

namespace apprentice::demo_tools {
namespace {

policy::PolicyConfig PolicyConfigFor(const policy::PolicySnapshot& snapshot, Config config,
                                     const envs::EnvSpec& spec) {
  if (!config.Has("algorithm")) {
    if (snapshot.algorithm.empty())
      throw Error(ErrorCode::kConfig,
                  "policy snapshot names no algorithm; pass the run's --config");
    config.ApplyOverride("algorithm=" + snapshot.algorithm);
  }
  return policy::ReadPolicyConfig(config, spec);
}

}  // namespace

PolicyDemonstrator::PolicyDemonstrator(const policy::PolicySnapshot& snapshot, Config run_config,
                                       const envs::EnvSpec& spec)
    : policy_(PolicyConfigFor(snapshot, std::move(run_config), spec), 0),
      version_(snapshot.version) {
  policy::LoadInto(snapshot, policy_);
}

void PolicyDemonstrator::Act(envs::Env&, std::span<const float> obs, std::span<float> action) {
  policy_.Act(obs, 1, /*deterministic=*/true, rng_, action, {});
}

std::unique_ptr<Demonstrator> MakeScriptedDemonstrator(const envs::Env& env,
                                                       const ShootingOptions& shooting,
                                                       std::string* name) {
  const std::string& task = env.spec().name;
  auto set = [&](const char* n) {
    if (name) *name = n;
  };
  if (dynamic_cast<const envs::InsertionEnv*>(&env)) {
    set("ceres-ik-insertion-script");
    return std::make_unique<InsertionScript>(env);
  }
  if (task.starts_with("cartpole")) {
    set("cartpole-linear-feedback");
    return std::make_unique<CartPoleController>();
  }
  if (task.starts_with("mountaincar")) {
    set("mountaincar-energy-pumping");
    return std::make_unique<MountainCarController>();
  }
  if (task.starts_with("inverted-pendulum") || task.starts_with("inverted-double-pendulum") ||
      task.starts_with("reacher")) {
    auto demo = std::make_unique<ShootingDemonstrator>(env, shooting);
    if (name) *name = "ceres-shooting-mpc-h" + std::to_string(demo->horizon());
    return demo;
  }
  if (task == "humanoid" || task.starts_with("humanoid-sparse")) {
    set("humanoid-balance-lqr");
    return std::make_unique<BalanceLqr>(env);
  }
  throw Error(
      ErrorCode::kInvalidArgument,
      "script: no scripted demonstrator for task '" + task +
          "' (scripted: peg-insertion, clip-insertion (and -shaped), inverted-pendulum, "
          "inverted-double-pendulum(-sparse4), reacher(-sparse1), cartpole(-sparse2), "
          "mountaincar(-sparse1), humanoid(-sparse3)); record one from a policy snapshot instead");
}

}  // namespace apprentice::demo_tools
