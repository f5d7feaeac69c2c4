// Where demonstration actions come from: a policy snapshot (record) or a scripted demonstrator
// chosen by task (script).
#pragma once

#include <memory>
#include <random>
#include <string>

#include "core/common/config.h"
#include "core/policy/acting_policy.h"
#include "core/policy/policy_file.h"
#include "tools/demos/demonstrator.h"
#include "tools/demos/shooting.h"

namespace apprentice::demo_tools {

// Runs a policy snapshot's deterministic (mean) action. The network shape comes from run_config
// (algorithm, policy.*: core/policy/policy_config.h); when run_config has no algorithm the
// snapshot's is used. Error(kLayoutMismatch) when the snapshot is another network (pass the run's
// config).
class PolicyDemonstrator final : public Demonstrator {
 public:
  PolicyDemonstrator(const policy::PolicySnapshot& snapshot, Config run_config,
                     const envs::EnvSpec& spec);
  void Act(envs::Env& env, std::span<const float> obs, std::span<float> action) override;
  uint64_t version() const { return version_; }

 private:
  policy::ActingPolicy policy_;
  std::mt19937_64 rng_{0};
  uint64_t version_;
};

// The scripted demonstrator for env's task: InsertionScript for the arm insertion tasks,
// ShootingDemonstrator for inverted-pendulum / inverted-double-pendulum / reacher (and sparse
// variants), CartPoleController / MountainCarController for the classic tasks, BalanceLqr for
// humanoid (and its sparse variants).
// Error(kInvalidArgument) naming the task and the supported ones otherwise. *name gets a short
// name of the demonstrator for the dataset's source attribute.
std::unique_ptr<Demonstrator> MakeScriptedDemonstrator(const envs::Env& env,
                                                       const ShootingOptions& shooting,
                                                       std::string* name);

}  // namespace apprentice::demo_tools
