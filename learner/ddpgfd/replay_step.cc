#include "learner/ddpgfd/replay_step.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "core/common/error.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/envs/registry.h"
#include "core/policy/policy_config.h"
#include "core/replay/shards.h"
#include "core/runtime/config_check.h"
#include "core/runtime/rate_meter.h"
#include "core/shaping/discriminator_follower.h"
#include "core/shaping/discriminator_model.h"
#include "learner/checkpoint_file.h"
#include "learner/ddpgfd/agent.h"
#include "learner/ddpgfd/sequence_shaping.h"
#include "learner/ddpgfd/settings.h"
#include "learner/learner_stats.h"
#include "learner/sample_client.h"
#include "learner/sharded_sample_client.h"

namespace apprentice::learner::ddpgfd {
namespace {

using Clock = std::chrono::steady_clock;

struct Counters {
  uint64_t pretrain_updates = 0;
  uint64_t train_updates = 0;
  uint64_t nonfinite = 0;
};

class ReplayStep final : public LearnerAlgorithm {
 public:
  ReplayStep(dds::Node& node, const Config& config)
      : node_(node),
        config_(config),
        settings_(ReadDdpgfdSettings(config)),
        spec_(envs::MakeEnv(config.Get<std::string>("task.name"), config.Section("task"))->spec()),
        agent_(settings_, policy::ReadPolicyConfig(config, spec_), settings_.seed),
        progress_(node),
        shards_(replay::ReadReplayShards(config)) {
    if (settings_.shaping.uses_discriminator()) StartShaping(config);
    const double spi =
        config.Get<double>("replay.tables." + settings_.table + ".samples_per_insert", 0.0);
    if (spi > 0) {
      const double ratio = spi / settings_.batch_size;
      spdlog::info("replay ratio: {:.3g} updates per env step (samples_per_insert {} / batch {})",
                   ratio, spi, settings_.batch_size);
      if (settings_.updates_per_env_step > 0 &&
          std::abs(ratio - settings_.updates_per_env_step) > 1e-3 * ratio)
        spdlog::warn(
            "learner.updates_per_env_step {} disagrees with the replay's samples_per_insert / "
            "batch = {}",
            settings_.updates_per_env_step, ratio);
    }
  }

  const std::string& name() const override { return settings_.algorithm; }
  double stats_period_s() const override { return settings_.stats_period_s; }
  double checkpoint_every_s() const override { return settings_.checkpoint_every_s; }
  const std::string& checkpoint_path() const override { return settings_.checkpoint_path; }

  // Resumed: actors continue at once with the restored weights (as version v+1).
  bool PublishAtStart(const ShellState& state) const override { return state.policy_version > 0; }

  void Start(const ShellState& /*state*/) override {
    SampleClientOptions co;
    co.obs_dim = static_cast<uint32_t>(spec_.obs_dim);
    co.act_dim = static_cast<uint32_t>(spec_.act_dim);
    co.prefetch = settings_.prefetch;
    co.replay_id = runtime::ReadDdsTrust(config_).replay_id;
    pretraining_ = counters_.pretrain_updates < settings_.pretrain_steps;
    ShardedSampleOptions so;
    so.shards = shards_;
    so.run = node_.run_id();
    if (!co.replay_id.empty()) so.replay_id = co.replay_id;
    const std::string table = "replay.tables." + settings_.table + ".";
    so.min_size_to_sample = config_.Get<uint64_t>(table + "min_size_to_sample", 1000);
    so.beta0 = settings_.table == "prioritized" ? config_.Get<double>(table + "beta0", 0.4) : 1.0;
    so.seed = settings_.seed * 7919 + 17;
    client_ = std::make_unique<ShardedSampleClient>(node_, co, so,
                                                    pretraining_ ? PretrainSpec() : TrainSpec());
    update_rate_.Rate(agent_.updates());  // a resumed count is not a burst of updates
    phase_start_ = Clock::now();
    if (pretraining_) {
      spdlog::info("pretraining on demonstrations: {} updates ({})",
                   settings_.pretrain_steps - counters_.pretrain_updates,
                   settings_.pretrain_actor ? "critic and actor" : "critic only");
    } else {
      LogTraining();
    }
  }

  StepResult Step(const ShellState& state) override {
    if (pretraining_ && counters_.pretrain_updates >= settings_.pretrain_steps) {
      spdlog::info("pretraining done after {} updates", counters_.pretrain_updates);
      pretraining_ = false;
      client_->Reconfigure(TrainSpec());
      phase_start_ = Clock::now();
      warned_wait_ = false;
      LogTraining();
      return settings_.pretrain_actor || state.policy_version == 0 ? StepResult::kPublish
                                                                   : StepResult::kIdle;
    }
    std::string message;
    const NextStatus st = client_->Next(&batch_, std::chrono::milliseconds(200), &message);
    if (st == NextStatus::kBadRequest)
      throw Error(ErrorCode::kConfig,
                  "replay server rejected the learner's sample request: " + message);
    if (st != NextStatus::kOk) {
      if (!warned_wait_ && Clock::now() - phase_start_ > std::chrono::seconds(30)) {
        const SampleClientCounters c = client_->counters();
        spdlog::warn(
            "no batch after 30 s (requests {}, not ready {}, lost {}): is the replay server up "
            "and filling?",
            c.requests, c.not_ready, c.lost);
        warned_wait_ = true;
      }
      return StepResult::kIdle;
    }
    const bool warming = !pretraining_ && counters_.train_updates < settings_.critic_warmup;
    const UpdateMode mode = pretraining_ ? (settings_.pretrain_actor ? UpdateMode::kPretrainBoth
                                                                     : UpdateMode::kPretrainCritic)
                            : warming    ? UpdateMode::kPretrainCritic
                                         : UpdateMode::kTrain;
    const UpdateReport& r = agent_.Update(batch_, mode);
    if (!r.finite) {
      if (++counters_.nonfinite % 100 == 1) spdlog::warn("non-finite critic loss: update skipped");
      return StepResult::kIdle;
    }
    (pretraining_ ? counters_.pretrain_updates : counters_.train_updates) += 1;
    Record(r);
    if (settings_.send_priorities) SendPriorities(batch_);
    // The policy does not change while the critic warms up: nothing new to publish.
    const bool publish_now = pretraining_ ? settings_.pretrain_actor : !warming;
    if (publish_now && agent_.updates() % settings_.publish_every == 0) return StepResult::kPublish;
    return StepResult::kUpdated;
  }

  bool Done() override {
    if (pretraining_ || settings_.max_updates == 0 ||
        counters_.train_updates < settings_.max_updates)
      return false;
    spdlog::info("reached learner.max_updates = {}", settings_.max_updates);
    return true;
  }

  void Poll() override {
    if (follower_) PollDiscriminator();
  }

  void Close() override { client_->Close(); }
  bool PublishAtExit() const override { return agent_.updates() > 0; }
  void Finish(const ShellState& state) override {
    spdlog::info("stopped after {} updates ({} pretraining), policy version {}", agent_.updates(),
                 counters_.pretrain_updates, state.policy_version);
  }

 private:
  SampleSpec PretrainSpec() const {
    SampleSpec s = TrainSpec();
    s.min_demo_fraction = 1.0f;
    return s;
  }
  SampleSpec TrainSpec() const {
    SampleSpec s;
    s.table = settings_.table;
    s.batch_size = settings_.batch_size;
    s.sequence_length = settings_.n_step + 1;
    s.min_demo_fraction = settings_.min_demo_fraction;
    s.timeout_ms = settings_.request_timeout_ms;
    return s;
  }

  void LogTraining() const {
    spdlog::info("training on table '{}' (batch {}, n {}, {})", settings_.table,
                 settings_.batch_size, settings_.n_step, settings_.algorithm);
    if (counters_.train_updates < settings_.critic_warmup)
      spdlog::info("critic only for the first {} training updates ({} left)",
                   settings_.critic_warmup, settings_.critic_warmup - counters_.train_updates);
  }

  // POfD shaping: follow the discriminator weights topic; every batch's rewards are rewritten
  // with the newest weights (polled before each update) before the agent computes its targets.
  void StartShaping(const Config& config) {
    d_model_ = std::make_unique<shaping::DiscriminatorModel>(
        shaping::ReadDiscriminatorSpec(config, spec_), spec_, settings_.seed);
    follower_ = std::make_unique<shaping::DiscriminatorFollower>(
        node_, *d_model_, shaping::FollowerOptions{settings_.discriminator_stale_s});
    shaper_ = std::make_unique<SequenceShaper>(*d_model_);
    agent_.set_reward_rewriter(
        [this](const replay::SampleBatch& batch, std::vector<float>& rewards) {
          RewriteRewards(batch, rewards);
        });
    const shaping::ShapingSettings& sh = settings_.shaping;
    spdlog::info(
        "POfD shaping: r' = {}·r + λ1·(−log D_w), λ1 {} ({} to {} over {} env steps); "
        "discriminator weights from the topic, unshaped rewards until the first arrive",
        sh.env_weight, sh.lambda1.initial, shaping::ScheduleKindName(sh.lambda1.kind),
        sh.lambda1.final_value, sh.lambda1.steps);
  }

  void RewriteRewards(const replay::SampleBatch& batch, std::vector<float>& rewards) {
    const shaping::ShapingTerms terms = settings_.shaping.At(progress_.env_steps());
    lambda1_ = terms.lambda1;
    if (follower_->has_weights()) {
      const SequenceShapingReport& rep = shaper_->Shape(batch, terms, rewards);
      mean_bonus_.Add(rep.mean_bonus);
      mean_term_.Add(rep.mean_term);
      discriminator_version_ = follower_->version();
      ++shaped_updates_;
      shaped_ = true;
    } else {
      WeightEnvRewards(batch, terms.env_weight, rewards);
      ++unshaped_updates_;
      shaped_ = false;
    }
  }

  void PollDiscriminator() {
    if (follower_->PollAndLog() && follower_->loads() == 1)
      spdlog::info("shaping starts after {} unshaped updates", unshaped_updates_);
  }

  void Record(const UpdateReport& r) {
    critic_loss_.Add(r.critic_loss);
    critic_loss_1_.Add(r.critic_loss_1);
    critic_loss_n_.Add(r.critic_loss_n);
    if (r.actor_updated) {
      actor_loss_.Add(r.actor_loss);
      bc_loss_.Add(r.bc_loss);
      q_filter_.Add(r.q_filter_kept);
      actor_grad_.Add(r.actor_grad_norm);
    }
    mean_q_.Add(r.mean_q);
    if (r.has_demo) mean_q_demo_.Add(r.mean_q_demo);
    if (r.has_agent) {
      mean_q_agent_.Add(r.mean_q_agent);
      mean_q_pi_agent_.Add(r.mean_q_pi_agent);
    }
    td_.Add(r.mean_abs_td);
    priority_.Add(r.priority_mean);
    demo_fraction_.Add(r.demo_fraction);
    critic_grad_.Add(r.critic_grad_norm);
  }

  void SendPriorities(replay::SampleBatch& batch) {
    priorities_ = agent_.priorities();
    client_->SendPriorities(batch, priorities_, agent_.updates());  // each row to its shard
  }

 public:
  PolicySnapshot Policy() override {
    progress_.Poll();
    PolicySnapshot p;
    p.parameters = &agent_.policy().parameters();
    if (const nets::RunningNormaliser* norm = agent_.normaliser(); norm != nullptr)
      p.normaliser = norm->state();
    p.updates = agent_.updates();
    p.env_steps = progress_.env_steps();
    return p;
  }

  LearnerStatsFields Stats(const ShellState& state, bool final) override {
    const ShardedSampleClient& client = *client_;
    progress_.Poll();
    const auto now = Clock::now();
    const double wall = std::chrono::duration<double>(now - last_stats_time_).count();
    const double wait = client.wait_seconds();
    LearnerStatsFields f;
    f.updates = agent_.updates();
    f.updates_per_s = update_rate_.Rate(agent_.updates());
    f.env_steps = progress_.env_steps();
    f.policy_version = state.policy_version;
    f.discriminator_version = discriminator_version_;
    f.critic_loss = critic_loss_.Take();
    f.actor_loss = actor_loss_.Take();
    f.mean_q = mean_q_.Take();
    f.mean_abs_td_error = td_.Take();
    f.priority_mean = priority_.Take();
    f.sample_wait_fraction = wall > 0 ? std::min(1.0, (wait - last_wait_s_) / wall) : 0.0;
    last_wait_s_ = wait;
    last_stats_time_ = now;
    const SampleClientCounters c = client.counters();
    f.extra = {
        {"pretrain_updates", static_cast<double>(counters_.pretrain_updates)},
        {"train_updates", static_cast<double>(counters_.train_updates)},
        {"critic_loss_1", critic_loss_1_.Take()},
        {"critic_loss_n", critic_loss_n_.Take()},
        {"bc_loss", bc_loss_.Take()},
        {"q_filter_kept", q_filter_.Take()},
        {"demo_fraction", demo_fraction_.Take()},
        {"mean_q_demo", mean_q_demo_.Take()},
        {"mean_q_agent", mean_q_agent_.Take()},
        {"mean_q_pi_agent", mean_q_pi_agent_.Take()},
        {"critic_grad_norm", critic_grad_.Take()},
        {"actor_grad_norm", actor_grad_.Take()},
        {"actor_updates", static_cast<double>(agent_.actor_updates())},
        {"sample_requests", static_cast<double>(c.requests)},
        {"sample_not_ready", static_cast<double>(c.not_ready)},
        {"sample_lost", static_cast<double>(c.lost)},
        {"sample_rejected", static_cast<double>(c.rejected)},
        {"sample_unsolicited", static_cast<double>(c.unsolicited)},
        {"sample_foreign", static_cast<double>(c.foreign)},
        {"sample_bad_requests", static_cast<double>(c.bad_requests)},
        {"rejects", static_cast<double>(c.rejected + c.unsolicited + c.foreign)},
        {"weights_published", static_cast<double>(state.weights_published)},
        {"nonfinite_updates", static_cast<double>(counters_.nonfinite)},
        {"replay_size", static_cast<double>(progress_.replay_size())},
        {"paused", state.paused ? 1.0 : 0.0},
    };
    if (client.shards() > 1) {  // the split across replay shards (replay_server/README.md)
      const std::vector<ShardFigures> shards = client.figures();
      for (size_t k = 0; k < shards.size(); ++k) {
        const std::string p = "shard" + std::to_string(k) + ".";
        f.extra.emplace_back(p + "rows", static_cast<double>(shards[k].rows));
        f.extra.emplace_back(p + "expected_rows", shards[k].expected_rows);
        f.extra.emplace_back(p + "mass", shards[k].mass);
        f.extra.emplace_back(p + "priority_keys", static_cast<double>(shards[k].priority_keys));
      }
    }
    if (follower_) {
      // discriminator_version (the field) is the version the last shaped batch used; the newest
      // loaded one is polled before every update, so they differ only between a load and the next
      // update. discriminator_age_s is the staleness; discriminator_stale = 1 is the warning.
      f.extra.insert(
          f.extra.end(),
          {
              {"shaping_active", shaped_ ? 1.0 : 0.0},
              {"lambda1", lambda1_},
              {"mean_bonus", mean_bonus_last_ = mean_bonus_.Take()},
              {"mean_shaping_term", mean_term_.Take()},
              {"shaped_updates", static_cast<double>(shaped_updates_)},
              {"unshaped_updates", static_cast<double>(unshaped_updates_)},
              {"discriminator_newest_version", static_cast<double>(follower_->version())},
              {"discriminator_age_s", follower_->age_s()},
              {"discriminator_stale", follower_->stale() ? 1.0 : 0.0},
              {"discriminator_alive", follower_->alive() ? 1.0 : 0.0},
              {"discriminator_loads", static_cast<double>(follower_->loads())},
              {"discriminator_rejected", static_cast<double>(follower_->rejected())},
          });
    }
    const bool log_now = final || ++stats_count_ % 10 == 0;
    if (log_now && follower_)
      spdlog::info(
          "shaping {} with discriminator v{} (newest {}), λ1 {:.3g}, mean −log D {:.3g}, "
          "{} shaped / {} unshaped updates",
          shaped_ ? "on" : "off (no weights yet)", discriminator_version_, follower_->Describe(),
          lambda1_, mean_bonus_last_, shaped_updates_, unshaped_updates_);
    if (log_now)
      spdlog::info(
          "updates {} ({:.0f}/s) env steps {} v{} critic {:.4g} actor {:.4g} Q {:.3g} |td| {:.3g} "
          "wait {:.0f}% [requests {} ok {} not ready {} lost {} ignored {} rejected {} seen {} "
          "in flight {} servers {}]",
          f.updates, f.updates_per_s, f.env_steps, f.policy_version, f.critic_loss, f.actor_loss,
          f.mean_q, f.mean_abs_td_error, 100 * f.sample_wait_fraction, c.requests, c.ok,
          c.not_ready, c.lost, c.ignored, c.rejected, c.replies_seen, c.in_flight,
          c.matched_servers);
    return f;
  }

  void SaveCheckpoint(const ShellState& state) override {
    const auto start = Clock::now();
    CheckpointWriter w;
    agent_.Save(w);
    w.PutString("learner.algorithm", settings_.algorithm);
    w.PutU64("learner.policy_version", state.policy_version);
    w.PutU64("learner.pretrain_updates", counters_.pretrain_updates);
    w.PutU64("learner.train_updates", counters_.train_updates);
    w.PutU64("learner.nonfinite", counters_.nonfinite);
    w.PutU64("learner.env_steps", progress_.env_steps());
    w.WriteTo(settings_.checkpoint_path);
    spdlog::info("checkpoint {} written in {:.3f} s (version {}, {} updates)",
                 settings_.checkpoint_path,
                 std::chrono::duration<double>(Clock::now() - start).count(), state.policy_version,
                 agent_.updates());
  }

  uint64_t LoadCheckpoint(const std::string& path) override {
    const CheckpointReader r = CheckpointReader::ReadFrom(path);
    const std::string algorithm = r.GetString("learner.algorithm");
    if (algorithm != settings_.algorithm)
      throw Error(ErrorCode::kLayoutMismatch, path + ": checkpoint of algorithm '" + algorithm +
                                                  "', config says '" + settings_.algorithm + "'");
    agent_.Load(r);
    const uint64_t policy_version = r.GetU64("learner.policy_version");
    counters_.pretrain_updates = r.GetU64("learner.pretrain_updates");
    counters_.train_updates = r.GetU64("learner.train_updates");
    counters_.nonfinite = r.GetU64("learner.nonfinite");
    spdlog::info("resumed from {}: version {}, {} updates ({} pretraining)", path, policy_version,
                 agent_.updates(), counters_.pretrain_updates);
    return policy_version;
  }

 private:
  dds::Node& node_;
  const Config& config_;
  DdpgfdSettings settings_;
  envs::EnvSpec spec_;
  DdpgfdAgent agent_;
  ReplayProgress progress_;
  int shards_;                                   // replay.shards
  std::unique_ptr<ShardedSampleClient> client_;  // from Start()
  replay::SampleBatch batch_;
  bool pretraining_ = false, warned_wait_ = false;
  Clock::time_point phase_start_;
  runtime::RateMeter update_rate_;
  Counters counters_;
  std::vector<float> priorities_;
  // POfD shaping (null unless learner.shaping asks for a discriminator).
  std::unique_ptr<shaping::DiscriminatorModel> d_model_;
  std::unique_ptr<shaping::DiscriminatorFollower> follower_;
  std::unique_ptr<SequenceShaper> shaper_;
  WindowMean mean_bonus_, mean_term_;
  double lambda1_ = 0, mean_bonus_last_ = 0;
  uint64_t discriminator_version_ = 0, shaped_updates_ = 0, unshaped_updates_ = 0;
  bool shaped_ = false;
  WindowMean critic_loss_, critic_loss_1_, critic_loss_n_, actor_loss_, bc_loss_, q_filter_,
      mean_q_, mean_q_demo_, mean_q_agent_, mean_q_pi_agent_, td_, priority_, demo_fraction_,
      critic_grad_, actor_grad_;
  Clock::time_point last_stats_time_ = Clock::now();
  double last_wait_s_ = 0;
  uint64_t stats_count_ = 0;
};

}  // namespace

std::unique_ptr<LearnerAlgorithm> MakeReplayStep(dds::Node& node, const Config& config) {
  return std::make_unique<ReplayStep>(node, config);
}

}  // namespace apprentice::learner::ddpgfd
