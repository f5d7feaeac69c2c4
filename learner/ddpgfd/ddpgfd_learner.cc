#include "learner/ddpgfd/ddpgfd_learner.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>

#include <spdlog/spdlog.h>

#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/envs/registry.h"
#include "core/policy/policy_config.h"
#include "core/runtime/control_listener.h"
#include "core/runtime/rate_meter.h"
#include "core/runtime/run_config_channel.h"
#include "learner/checkpoint_file.h"
#include "learner/ddpgfd/agent.h"
#include "learner/ddpgfd/settings.h"
#include "learner/learner_stats.h"
#include "learner/sample_client.h"
#include "learner/weights_publisher.h"

namespace apprentice::learner::ddpgfd {
namespace {

using Clock = std::chrono::steady_clock;

struct Counters {
  uint64_t policy_version = 0;
  uint64_t pretrain_updates = 0;
  uint64_t train_updates = 0;
  uint64_t nonfinite = 0;
};

class DdpgfdLearner {
 public:
  DdpgfdLearner(dds::Node& node, const Config& config, const LearnerOptions& options)
      : node_(node),
        config_(config),
        settings_(ReadDdpgfdSettings(config)),
        spec_(envs::MakeEnv(config.Get<std::string>("task.name"), config.Section("task"))->spec()),
        agent_(settings_, policy::ReadPolicyConfig(config, spec_), settings_.seed),
        run_config_(node),
        weights_(node, settings_.algorithm),
        stats_(node, settings_.algorithm),
        progress_(node),
        control_(node, "learner"),
        priority_writer_(node),
        stats_ticker_(std::chrono::milliseconds(static_cast<int64_t>(settings_.stats_period_s * 1000))) {
    if (settings_.shaping_lambda1 > 0)
      throw Error(ErrorCode::kConfig,
                  config.source() + ": field 'learner.shaping.lambda1': POfD reward shaping needs "
                                    "core/shaping/reward_shaping.h, which this build does not have yet");
    if (options.resume) Resume();
    const double spi = config.Get<double>("replay.tables." + settings_.table + ".samples_per_insert", 0.0);
    if (spi > 0) {
      const double ratio = spi / settings_.batch_size;
      spdlog::info("replay ratio: {:.3g} updates per env step (samples_per_insert {} / batch {})", ratio, spi,
                   settings_.batch_size);
      if (settings_.updates_per_env_step > 0 && std::abs(ratio - settings_.updates_per_env_step) > 1e-3 * ratio)
        spdlog::warn("learner.updates_per_env_step {} disagrees with the replay's samples_per_insert / batch = {}",
                     settings_.updates_per_env_step, ratio);
    }
  }

  void Run() {
    run_config_.Publish(config_);
    if (counters_.policy_version > 0) PublishWeights();  // resumed: actors continue at once
    SampleClientOptions co;
    co.obs_dim = static_cast<uint32_t>(spec_.obs_dim);
    co.act_dim = static_cast<uint32_t>(spec_.act_dim);
    co.prefetch = settings_.prefetch;
    const bool pretrain = counters_.pretrain_updates < settings_.pretrain_steps;
    SampleClient client(node_, co, pretrain ? PretrainSpec() : TrainSpec());
    start_ = Clock::now();
    last_checkpoint_ = start_;
    update_rate_.Rate(agent_.updates());  // a resumed count is not a burst of updates
    if (pretrain) {
      spdlog::info("pretraining on demonstrations: {} updates ({})", settings_.pretrain_steps - counters_.pretrain_updates,
                   settings_.pretrain_actor ? "critic and actor" : "critic only");
      Loop(client, true);
      if (!stop_) {
        spdlog::info("pretraining done after {} updates", counters_.pretrain_updates);
        if (settings_.pretrain_actor || counters_.policy_version == 0) PublishWeights();
        client.Reconfigure(TrainSpec());
      }
    }
    if (!stop_) {
      spdlog::info("training on table '{}' (batch {}, n {}, {})", settings_.table, settings_.batch_size,
                   settings_.n_step, settings_.algorithm);
      Loop(client, false);
    }
    client.Close();
    PublishStats(client, true);
    if (agent_.updates() > 0) PublishWeights();
    WriteCheckpoint();
    spdlog::info("stopped after {} updates ({} pretraining), policy version {}", agent_.updates(),
                 counters_.pretrain_updates, counters_.policy_version);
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

  void Loop(SampleClient& client, bool pretraining) {
    replay::SampleBatch batch;
    const UpdateMode mode = !pretraining ? UpdateMode::kTrain
                            : settings_.pretrain_actor ? UpdateMode::kPretrainBoth
                                                       : UpdateMode::kPretrainCritic;
    bool warned_wait = false;
    const auto phase_start = Clock::now();
    while (!stop_) {
      if (pretraining && counters_.pretrain_updates >= settings_.pretrain_steps) return;
      if (!pretraining && settings_.max_updates > 0 && counters_.train_updates >= settings_.max_updates) {
        spdlog::info("reached learner.max_updates = {}", settings_.max_updates);
        stop_ = true;
        return;
      }
      Housekeeping(client);
      if (stop_) return;
      if (paused_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        continue;
      }
      std::string message;
      const NextStatus st = client.Next(&batch, std::chrono::milliseconds(200), &message);
      if (st == NextStatus::kBadRequest)
        throw Error(ErrorCode::kConfig, "replay server rejected the learner's sample request: " + message);
      if (st != NextStatus::kOk) {
        if (!warned_wait && Clock::now() - phase_start > std::chrono::seconds(30)) {
          const SampleClientCounters c = client.counters();
          spdlog::warn("no batch after 30 s (requests {}, not ready {}, lost {}): is the replay server up "
                       "and filling?", c.requests, c.not_ready, c.lost);
          warned_wait = true;
        }
        continue;
      }
      const UpdateReport& r = agent_.Update(batch, mode);
      if (!r.finite) {
        if (++counters_.nonfinite % 100 == 1) spdlog::warn("non-finite critic loss: update skipped");
        continue;
      }
      (pretraining ? counters_.pretrain_updates : counters_.train_updates) += 1;
      Record(r);
      if (settings_.send_priorities) SendPriorities(batch);
      const bool publish_now = pretraining ? settings_.pretrain_actor : true;
      if (publish_now && agent_.updates() % settings_.publish_every == 0) PublishWeights();
    }
  }

  void Housekeeping(SampleClient& client) {
    if (TerminationRequested()) {
      spdlog::info("signal {}: checkpointing and stopping", TerminationSignal());
      stop_ = true;
    }
    bool checkpoint = false;
    for (runtime::Command c : control_.Poll()) {
      switch (c) {
        case runtime::Command::kPause: paused_ = true; break;
        case runtime::Command::kResume: paused_ = false; break;
        case runtime::Command::kCheckpoint: checkpoint = true; break;
        case runtime::Command::kStop: stop_ = true; break;
      }
    }
    if (settings_.checkpoint_every_s > 0 &&
        std::chrono::duration<double>(Clock::now() - last_checkpoint_).count() >= settings_.checkpoint_every_s)
      checkpoint = true;
    if (checkpoint && !stop_) WriteCheckpoint();  // on stop the exit path writes it
    if (stats_ticker_.Due()) PublishStats(client, false);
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
    td_.Add(r.mean_abs_td);
    priority_.Add(r.priority_mean);
    demo_fraction_.Add(r.demo_fraction);
    critic_grad_.Add(r.critic_grad_norm);
  }

  void SendPriorities(replay::SampleBatch& batch) {
    priorities_ = agent_.priorities();
    dds::PriorityUpdate msg{};
    dds::SetString(msg.table, settings_.table);
    msg.learner_updates = agent_.updates();
    dds::Borrow(msg.keys, batch.keys);
    dds::Borrow(msg.priorities, priorities_);
    priority_writer_.Write(msg);
  }

  void PublishWeights() {
    progress_.Poll();
    const nets::RunningNormaliser* norm = agent_.normaliser();
    nets::NormaliserState state;
    if (norm != nullptr) state = norm->state();
    weights_.Publish(agent_.policy().parameters(), norm != nullptr ? &state : nullptr, ++counters_.policy_version,
                     agent_.updates(), progress_.env_steps());
  }

  void PublishStats(const SampleClient& client, bool final) {
    progress_.Poll();
    const auto now = Clock::now();
    const double wall = std::chrono::duration<double>(now - last_stats_time_).count();
    const double wait = client.wait_seconds();
    LearnerStatsFields f;
    f.updates = agent_.updates();
    f.updates_per_s = update_rate_.Rate(agent_.updates());
    f.env_steps = progress_.env_steps();
    f.policy_version = counters_.policy_version;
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
        {"critic_grad_norm", critic_grad_.Take()},
        {"actor_grad_norm", actor_grad_.Take()},
        {"actor_updates", static_cast<double>(agent_.actor_updates())},
        {"sample_requests", static_cast<double>(c.requests)},
        {"sample_not_ready", static_cast<double>(c.not_ready)},
        {"sample_lost", static_cast<double>(c.lost)},
        {"sample_rejected", static_cast<double>(c.rejected)},
        {"weights_published", static_cast<double>(weights_.published())},
        {"nonfinite_updates", static_cast<double>(counters_.nonfinite)},
        {"replay_size", static_cast<double>(progress_.replay_size())},
        {"paused", paused_ ? 1.0 : 0.0},
    };
    stats_.Publish(f);
    if (final || ++stats_count_ % 10 == 0)
      spdlog::info("updates {} ({:.0f}/s) env steps {} v{} critic {:.4g} actor {:.4g} Q {:.3g} |td| {:.3g} wait {:.0f}% "
                   "[requests {} ok {} not ready {} lost {} ignored {} rejected {} seen {} in flight {} servers {}]",
                   f.updates, f.updates_per_s, f.env_steps, f.policy_version, f.critic_loss, f.actor_loss, f.mean_q,
                   f.mean_abs_td_error, 100 * f.sample_wait_fraction, c.requests, c.ok, c.not_ready, c.lost, c.ignored, c.rejected, c.replies_seen,
                   c.in_flight, c.matched_servers);
  }

  void WriteCheckpoint() {
    const auto start = Clock::now();
    CheckpointWriter w;
    agent_.Save(w);
    w.PutString("learner.algorithm", settings_.algorithm);
    w.PutU64("learner.policy_version", counters_.policy_version);
    w.PutU64("learner.pretrain_updates", counters_.pretrain_updates);
    w.PutU64("learner.train_updates", counters_.train_updates);
    w.PutU64("learner.nonfinite", counters_.nonfinite);
    w.PutU64("learner.env_steps", progress_.env_steps());
    w.WriteTo(settings_.checkpoint_path);
    last_checkpoint_ = Clock::now();
    spdlog::info("checkpoint {} written in {:.3f} s (version {}, {} updates)", settings_.checkpoint_path,
                 std::chrono::duration<double>(last_checkpoint_ - start).count(), counters_.policy_version,
                 agent_.updates());
  }

  void Resume() {
    const std::string& path = settings_.checkpoint_path;
    if (!std::filesystem::exists(path)) {
      spdlog::warn("--resume: no checkpoint at {} yet; starting fresh", path);
      return;
    }
    const CheckpointReader r = CheckpointReader::ReadFrom(path);
    const std::string algorithm = r.GetString("learner.algorithm");
    if (algorithm != settings_.algorithm)
      throw Error(ErrorCode::kLayoutMismatch,
                  path + ": checkpoint of algorithm '" + algorithm + "', config says '" + settings_.algorithm + "'");
    agent_.Load(r);
    counters_.policy_version = r.GetU64("learner.policy_version");
    counters_.pretrain_updates = r.GetU64("learner.pretrain_updates");
    counters_.train_updates = r.GetU64("learner.train_updates");
    counters_.nonfinite = r.GetU64("learner.nonfinite");
    spdlog::info("resumed from {}: version {}, {} updates ({} pretraining)", path, counters_.policy_version,
                 agent_.updates(), counters_.pretrain_updates);
  }

  dds::Node& node_;
  const Config& config_;
  DdpgfdSettings settings_;
  envs::EnvSpec spec_;
  DdpgfdAgent agent_;
  runtime::RunConfigPublisher run_config_;
  WeightsPublisher weights_;
  LearnerStatsPublisher stats_;
  ReplayProgress progress_;
  runtime::ControlListener control_;
  dds::Writer<dds::PriorityUpdate> priority_writer_;
  runtime::Ticker stats_ticker_;
  runtime::RateMeter update_rate_;
  Counters counters_;
  std::vector<float> priorities_;
  WindowMean critic_loss_, critic_loss_1_, critic_loss_n_, actor_loss_, bc_loss_, q_filter_, mean_q_, td_, priority_,
      demo_fraction_, critic_grad_, actor_grad_;
  Clock::time_point start_, last_checkpoint_, last_stats_time_ = Clock::now();
  double last_wait_s_ = 0;
  uint64_t stats_count_ = 0;
  bool stop_ = false, paused_ = false;
};

}  // namespace

void RunDdpgfdLearner(dds::Node& node, const Config& config, const LearnerOptions& options) {
  DdpgfdLearner learner(node, config, options);
  learner.Run();
}

}  // namespace apprentice::learner::ddpgfd
