#include "learner/pofd/rollout_step.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/common/checksummed_file.h"
#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/discriminator/settings.h"
#include "core/discriminator/trainer.h"
#include "core/envs/registry.h"
#include "core/nets/serialisation.h"
#include "core/policy/policy_config.h"
#include "core/runtime/rate_meter.h"
#include "core/shaping/discriminator_follower.h"
#include "learner/pofd/agent.h"
#include "learner/pofd/chunk_collector.h"
#include "learner/pofd/iteration.h"
#include "learner/pofd/settings.h"

namespace apprentice::learner::pofd {
namespace {

using Clock = std::chrono::steady_clock;

class RolloutStep final : public LearnerAlgorithm {
 public:
  RolloutStep(dds::Node& node, const Config& config)
      : settings_(ReadOnPolicySettings(config)),
        spec_(envs::MakeEnv(config.Get<std::string>("task.name"), config.Section("task"))->spec()),
        agent_(settings_, policy::ReadPolicyConfig(config, spec_), settings_.seed),
        batch_(spec_.obs_dim, spec_.act_dim) {
    if (settings_.optimiser == Optimiser::kBc) {
      agent_.SetDemonstrations(LoadRunDemos(config, spec_));
    } else {
      collector_ = std::make_unique<ChunkCollector>(
          node, spec_.obs_dim, spec_.act_dim, std::max<size_t>(8 * settings_.batch_steps, 65536),
          &rejects_);
      if (settings_.uses_discriminator()) {
        if (settings_.discriminator == DiscriminatorSource::kLocal) {
          const auto ds = discriminator::ReadDiscriminatorSettings(config);
          local_d_ = std::make_unique<discriminator::DiscriminatorTrainer>(
              ds, spec_, LoadRunDemos(config, spec_));
          local_updates_ = ds.updates_per_round;
        } else {
          model_ = std::make_unique<shaping::DiscriminatorModel>(
              shaping::ReadDiscriminatorSpec(config, spec_), spec_, settings_.seed);
          follower_ = std::make_unique<shaping::DiscriminatorFollower>(
              node, *model_, shaping::FollowerOptions{settings_.discriminator_stale_s}, &rejects_);
        }
      }
    }
    spdlog::info(
        "learner {} ({}): task {} (obs {}, act {}), batches of {} steps, max lag {}, λ1 {} (w_env "
        "{}), "
        "λ2 {}, discriminator {}",
        settings_.algorithm, OptimiserName(settings_.optimiser), spec_.name, spec_.obs_dim,
        spec_.act_dim, settings_.batch_steps, settings_.max_policy_lag,
        settings_.shaping.At(0).lambda1, settings_.shaping.env_weight, settings_.lambda2,
        !settings_.uses_discriminator() ? "off" : (local_d_ ? "local" : "topic"));
  }

  const std::string& name() const override { return settings_.algorithm; }
  double stats_period_s() const override { return settings_.stats_period_s; }
  double checkpoint_every_s() const override { return settings_.checkpoint_every_s; }
  const std::string& checkpoint_path() const override { return settings_.checkpoint_path; }
  dds::RejectCounters* rejects() override { return &rejects_; }

  // v1 (or v+1 after a resume): actors act with these weights.
  bool PublishAtStart(const ShellState& /*state*/) const override { return true; }

  void Start(const ShellState& /*state*/) override {
    if (follower_ && settings_.wait_for_discriminator_s > 0) {
      spdlog::info("waiting up to {:.0f} s for discriminator weights",
                   settings_.wait_for_discriminator_s);
      const auto until =
          Clock::now() + std::chrono::duration<double>(settings_.wait_for_discriminator_s);
      while (!follower_->has_weights() && Clock::now() < until && !TerminationRequested())
        follower_->WaitForFirst(std::chrono::milliseconds(500));
      if (!follower_->has_weights())
        spdlog::warn("no discriminator weights yet: training without shaping until they arrive");
    }
    start_ = Clock::now();
  }

  StepResult Step(const ShellState& state) override {
    return Iterate(state.policy_version) ? StepResult::kPublish : StepResult::kIdle;
  }

  bool Done() override {
    return (settings_.max_iterations > 0 && counters_.iterations >= settings_.max_iterations) ||
           (settings_.max_env_steps > 0 && counters_.env_steps >= settings_.max_env_steps);
  }

  void Poll() override {
    if (follower_) follower_->PollAndLog();
  }

  PolicySnapshot Policy() override {
    PolicySnapshot p;
    p.parameters = &agent_.policy().parameters();
    if (agent_.normalises()) p.normaliser = agent_.normaliser().state();
    p.updates = agent_.updates();
    p.env_steps = counters_.env_steps;
    return p;
  }

  void Close() override {
    if (collector_) collector_->Close();
  }
  bool PublishAtExit() const override { return false; }  // every iteration published
  bool WaitForAcksAtExit() const override { return true; }
  void Finish(const ShellState& state) override {
    spdlog::info(
        "learner stopping: {} iterations, policy v{}, {} env steps, {} stale chunks dropped",
        counters_.iterations, state.policy_version, counters_.env_steps, Collector().stale_chunks);
  }

 private:
  CollectorCounters Collector() const {
    return collector_ ? collector_->counters() : CollectorCounters{};
  }

  // One iteration; false when no full batch arrived (nothing was updated).
  bool Iterate(uint64_t policy_version) {
    if (settings_.optimiser == Optimiser::kBc) {
      last_ = agent_.BcUpdate(settings_.bc.updates_per_iteration);
      ++counters_.iterations;
      return true;
    }
    const uint64_t min_version =
        policy_version > settings_.max_policy_lag ? policy_version - settings_.max_policy_lag : 1;
    collector_->DropOlderThan(min_version);
    const auto wait_start = Clock::now();
    const bool full = collector_->Fill(batch_, settings_.batch_steps, min_version,
                                       std::chrono::milliseconds(200));
    wait_s_ += std::chrono::duration<double>(Clock::now() - wait_start).count();
    if (!full) {
      if (Clock::now() - last_batch_ > std::chrono::duration<double>(settings_.collect_timeout_s)) {
        spdlog::warn("no full batch for {:.0f} s ({} of {} steps): are the actors running?",
                     settings_.collect_timeout_s, batch_.size(), settings_.batch_steps);
        last_batch_ = Clock::now();
      }
      return false;
    }
    last_batch_ = Clock::now();
    counters_.env_steps += batch_.size();
    const shaping::ShapingTerms terms = settings_.shaping.At(counters_.env_steps);
    lambda1_ = terms.lambda1;
    double lag = 0;
    for (uint64_t v : batch_.versions())
      lag += static_cast<double>(policy_version - std::min(v, policy_version));
    mean_lag_ = lag / static_cast<double>(batch_.size());
    if (local_d_) {
      local_d_->AddPolicySteps(
          std::span<const float>(batch_.obs().data(), batch_.size() * spec_.obs_dim),
          std::span<const float>(batch_.actions().data(), batch_.size() * spec_.act_dim),
          batch_.rewards(), static_cast<int>(batch_.size()));
      d_report_ = local_d_->Train(local_updates_);
      mean_bonus_ = ShapeBatch(local_d_->model(), terms, batch_);
      discriminator_version_ = local_d_->updates();
    } else if (follower_ && follower_->has_weights()) {
      mean_bonus_ = ShapeBatch(*model_, terms, batch_);
      discriminator_version_ = follower_->version();
      shaped_ = true;
    } else {
      // No discriminator weights (yet): w_env·r only.
      for (auto& r : batch_.training_rewards()) r *= terms.env_weight;
      shaped_ = false;
    }
    double reward = 0, dense = 0;
    for (size_t i = 0; i < batch_.size(); ++i) {
      reward += batch_.training_rewards()[i];
      dense += batch_.dense_rewards()[i];
    }
    mean_training_reward_ = reward / static_cast<double>(batch_.size());
    mean_dense_reward_ = dense / static_cast<double>(batch_.size());
    last_ = agent_.Update(batch_);
    if (!last_.finite) {
      ++nonfinite_;
      spdlog::error("iteration {}: non-finite update", counters_.iterations + 1);
    }
    agent_.ObserveBatch(batch_);
    batch_.Clear();
    ++counters_.iterations;
    return true;
  }

 public:
  LearnerStatsFields Stats(const ShellState& state, bool /*final*/) override {
    const CollectorCounters cc = Collector();
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    LearnerStatsFields s;
    s.updates = counters_.iterations;
    s.updates_per_s = rate_.Rate(counters_.iterations);
    s.env_steps = counters_.env_steps;
    s.policy_version = state.policy_version;
    s.discriminator_version = discriminator_version_;
    s.critic_loss = last_.value_loss;
    s.actor_loss = last_.policy_loss;
    s.mean_q = last_.mean_return;
    s.mean_abs_td_error = 0;
    s.priority_mean = 0;
    s.sample_wait_fraction = elapsed > 0 ? std::min(1.0, wait_s_ / elapsed) : 0.0;
    std::vector<std::pair<std::string, double>>& extra = s.extra;
    extra = {
        {"entropy", last_.entropy},
        {"approx_kl", last_.approx_kl},
        {"kl", last_.kl},
        {"clip_fraction", last_.clip_fraction},
        {"grad_norm", last_.grad_norm},
        {"explained_variance", last_.explained_variance},
        {"line_search_steps", static_cast<double>(last_.line_search_steps)},
        {"step_accepted", last_.step_accepted ? 1.0 : 0.0},
        {"mean_training_reward", mean_training_reward_},
        {"mean_dense_reward", mean_dense_reward_},
        {"mean_bonus", mean_bonus_},
        {"lambda1", lambda1_},
        {"mean_policy_lag", mean_lag_},
        {"stale_chunks", static_cast<double>(cc.stale_chunks)},
        {"stale_steps", static_cast<double>(cc.stale_steps)},
        {"overflow_chunks", static_cast<double>(cc.overflow_chunks)},
        {"ignored_chunks", static_cast<double>(cc.ignored_chunks)},
        {"rejected_samples", static_cast<double>(rejects_.Total())},
        {"weights_published", static_cast<double>(state.weights_published)},
        {"nonfinite_updates", static_cast<double>(nonfinite_)},
        {"paused", state.paused ? 1.0 : 0.0},
    };
    if (local_d_) {
      extra.push_back({"discriminator_loss", d_report_.loss});
      extra.push_back({"discriminator_expert_accuracy", d_report_.expert_accuracy});
      extra.push_back({"discriminator_policy_accuracy", d_report_.policy_accuracy});
    }
    if (follower_) {
      // The warning: 1 while training goes on with old weights of a dead or silent discriminator.
      extra.push_back({"discriminator_stale", follower_->stale() ? 1.0 : 0.0});
      extra.push_back({"discriminator_alive", follower_->alive() ? 1.0 : 0.0});
      extra.push_back({"discriminator_age_s", follower_->age_s()});
      extra.push_back({"discriminator_loads", static_cast<double>(follower_->loads())});
      extra.push_back({"shaping_active", shaped_ ? 1.0 : 0.0});
    }
    return s;
  }

  void SaveCheckpoint(const ShellState& state) override {
    if (settings_.checkpoint_path.empty()) return;
    try {
      CheckpointWriter w;
      w.PutString("learner.algorithm", settings_.algorithm);
      w.PutU64("learner.policy_version", state.policy_version);
      w.PutU64("learner.env_steps", counters_.env_steps);
      w.PutU64("learner.iterations", counters_.iterations);
      agent_.Save(w);
      w.WriteTo(settings_.checkpoint_path);
    } catch (const Error& e) {
      spdlog::error("learner checkpoint failed: {}", e.what());
    }
  }

  uint64_t LoadCheckpoint(const std::string& path) override {
    const CheckpointReader r = CheckpointReader::ReadFrom(path);
    const std::string algorithm = r.GetString("learner.algorithm");
    if (algorithm != settings_.algorithm)
      throw Error(ErrorCode::kLayoutMismatch, path + ": checkpoint of algorithm '" + algorithm +
                                                  "', config says '" + settings_.algorithm + "'");
    const uint64_t policy_version = r.GetU64("learner.policy_version");
    counters_.env_steps = r.GetU64("learner.env_steps");
    counters_.iterations = r.GetU64("learner.iterations");
    agent_.Load(r);
    spdlog::info("resumed {} at policy v{}, {} iterations, {} env steps from {}",
                 settings_.algorithm, policy_version, counters_.iterations, counters_.env_steps,
                 path);
    return policy_version;
  }

 private:
  OnPolicySettings settings_;
  envs::EnvSpec spec_;
  OnPolicyAgent agent_;
  dds::RejectCounters rejects_;
  std::unique_ptr<ChunkCollector> collector_;
  std::unique_ptr<shaping::DiscriminatorModel> model_;
  std::unique_ptr<shaping::DiscriminatorFollower> follower_;
  std::unique_ptr<discriminator::DiscriminatorTrainer> local_d_;
  int local_updates_ = 0;
  RolloutBatch batch_;
  runtime::RateMeter rate_;
  struct {
    uint64_t iterations = 0, env_steps = 0;
  } counters_;
  UpdateReport last_;
  discriminator::TrainReport d_report_;
  double mean_bonus_ = 0, lambda1_ = 0, mean_lag_ = 0, mean_training_reward_ = 0,
         mean_dense_reward_ = 0;
  double wait_s_ = 0;
  uint64_t discriminator_version_ = 0, nonfinite_ = 0;
  bool shaped_ = false;
  Clock::time_point start_ = Clock::now(), last_batch_ = Clock::now();
};

}  // namespace

std::unique_ptr<LearnerAlgorithm> MakeRolloutStep(dds::Node& node, const Config& config) {
  return std::make_unique<RolloutStep>(node, config);
}

}  // namespace apprentice::learner::pofd
