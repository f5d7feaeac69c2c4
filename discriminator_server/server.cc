#include "discriminator_server/server.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <vector>

#include "core/common/checksummed_file.h"
#include "core/common/error.h"
#include "core/common/signals.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/validation.h"
#include "core/dds/writer.h"
#include "core/demos/reader.h"
#include "core/envs/registry.h"
#include "core/nets/serialisation.h"
#include "core/runtime/control_listener.h"
#include "core/runtime/rate_meter.h"
#include "core/runtime/resume.h"

namespace apprentice::discriminator {
namespace {

using Clock = std::chrono::steady_clock;

class Server {
 public:
  Server(dds::Node& node, const Config& config, const ServerOptions& options)
      : node_(node),
        settings_(ReadDiscriminatorSettings(config)),
        env_(envs::MakeEnv(settings_.task, settings_.task_config)->spec()),
        trainer_(settings_, env_, LoadDemos()),
        chunk_reader_(node),
        chunk_validator_(node.run_id(), ChunkLimits(), &rejects_),
        weights_writer_(node),
        stats_writer_(node),
        control_(node, "discriminator", &rejects_),
        stats_ticker_(
            std::chrono::milliseconds(static_cast<int64_t>(settings_.stats_period_s * 1000))) {
    spdlog::info(
        "discriminator: task {} (obs {}, act {}), {} expert pairs from {}, window {}, rounds of {} "
        "updates every {} steps, batch {}, λ1 {} (w_env {})",
        settings_.task, env_.obs_dim, env_.act_dim, trainer_.expert_pairs(), settings_.demos_path,
        settings_.window_steps, settings_.updates_per_round, settings_.round_steps,
        settings_.batch_size, settings_.shaping.At(0).lambda1, settings_.shaping.env_weight);
    if (options.resume) Resume(options.allow_fresh);
  }

  ServerCounters Run() {
    if (version_ > 0) PublishWeights();  // resumed: learners get the restored weights at once
    last_checkpoint_ = Clock::now();
    bool stop = false;
    while (!stop && !TerminationRequested()) {
      if (chunk_reader_.Wait(std::chrono::milliseconds(50))) TakeChunks();
      for (auto c : control_.Poll()) {
        if (c == runtime::Command::kStop) stop = true;
        if (c == runtime::Command::kPause) paused_ = true;
        if (c == runtime::Command::kResume) paused_ = false;
        if (c == runtime::Command::kCheckpoint) Checkpoint();
      }
      if (!paused_ && trainer_.window_size() >= static_cast<size_t>(settings_.min_policy_steps) &&
          new_steps_ >= static_cast<uint64_t>(settings_.round_steps)) {
        Round();
      }
      if (stats_ticker_.Due()) PublishStats();
      if (settings_.checkpoint_every_s > 0 &&
          Clock::now() - last_checkpoint_ >
              std::chrono::duration<double>(settings_.checkpoint_every_s))
        Checkpoint();
      if (settings_.max_updates > 0 && trainer_.updates() >= settings_.max_updates) stop = true;
    }
    PublishStats();
    Checkpoint();
    weights_writer_.WaitForAcks(std::chrono::seconds(1));
    spdlog::info(
        "discriminator stopping: v{}, {} updates, {} policy steps ({} chunks, {} ignored, {} "
        "rejected)",
        version_, trainer_.updates(), counters_.steps, counters_.chunks, counters_.ignored_chunks,
        counters_.rejected_chunks);
    return counters_;
  }

 private:
  demos::DemoDataset LoadDemos() const {
    demos::ReadOptions ro;
    ro.expected_obs_dim = env_.obs_dim;
    ro.expected_act_dim = env_.act_dim;
    ro.task_name = settings_.task;
    demos::DemoDataset all = demos::ReadDataset(settings_.demos_path, ro);
    return demos::FirstEpisodes(all, settings_.demo_episodes);
  }

  dds::ValidationLimits ChunkLimits() const {
    dds::ValidationLimits l;
    l.obs_dim = static_cast<uint32_t>(env_.obs_dim);
    l.act_dim = static_cast<uint32_t>(env_.act_dim);
    return l;
  }

  void TakeChunks() {
    // Drain everything waiting so the actors' flow control never waits on this server.
    size_t taken = 0;
    do {
      const uint64_t before = chunk_validator_.rejected();
      taken = chunk_reader_.TakeValid(chunk_validator_, [&](const dds::TrajectoryChunk& c) {
        if ((c.evaluation && !settings_.use_evaluation_chunks) ||
            c.policy_version < settings_.min_policy_version) {
          ++counters_.ignored_chunks;
          return;
        }
        trainer_.AddPolicySteps(dds::View(c.observations), dds::View(c.actions),
                                dds::View(c.rewards), static_cast<int>(c.num_steps));
        ++counters_.chunks;
        counters_.steps += c.num_steps;
        new_steps_ += c.num_steps;
      });
      counters_.rejected_chunks += chunk_validator_.rejected() - before;
    } while (taken > 0);
  }

  void Round() {
    last_report_ = trainer_.Train(settings_.updates_per_round);
    new_steps_ = 0;
    ++counters_.rounds;
    ++version_;
    PublishWeights();
  }

  void PublishWeights() {
    const nets::FlatWeights flat = nets::ExportWeights(trainer_.model().net().parameters());
    values_ = flat.values;
    layout_ = flat.layout;
    const nets::NormaliserState norm = trainer_.model().normaliser().state();
    mean_ = norm.mean;
    var_ = norm.var;
    dds::DiscriminatorWeights msg{};
    msg.version = version_;
    msg.layout_hash = flat.layout_hash;
    msg.layout = layout_.data();
    dds::Borrow(msg.parameters, values_);
    if (norm.count > 0) {
      dds::Borrow(msg.input_mean, mean_);
      dds::Borrow(msg.input_var, var_);
    }
    msg.input_count = norm.count;
    msg.updates = trainer_.updates();
    if (weights_writer_.Write(msg) == dds::WriteResult::kOk) ++counters_.published;
  }

  void PublishStats() {
    const shaping::ShapingTerms terms = settings_.shaping.At(counters_.steps);
    DiscriminatorTrainer::RewardReport rewards;
    if (trainer_.window_size() > 0) rewards = trainer_.Rewards(terms, settings_.round_steps);
    dds::DiscriminatorStats s{};
    s.version = version_;
    s.updates = trainer_.updates();
    s.loss = last_report_.loss;
    s.expert_accuracy = last_report_.expert_accuracy;
    s.policy_accuracy = last_report_.policy_accuracy;
    s.mean_shaped_reward = rewards.mean_shaped_reward;
    const std::pair<const char*, double> extra[] = {
        {"entropy", last_report_.entropy},
        {"grad_norm", last_report_.grad_norm},
        {"mean_bonus", rewards.mean_bonus},
        {"mean_expert_bonus", rewards.mean_expert_bonus},
        {"lambda1", terms.lambda1},
        {"window_size", static_cast<double>(trainer_.window_size())},
        {"policy_steps", static_cast<double>(counters_.steps)},
        {"policy_steps_per_s", step_rate_.Rate(counters_.steps)},
        {"chunks", static_cast<double>(counters_.chunks)},
        {"ignored_chunks", static_cast<double>(counters_.ignored_chunks)},
        {"rejected_samples", static_cast<double>(rejects_.Total())},
        {"expert_pairs", static_cast<double>(trainer_.expert_pairs())},
        {"rounds", static_cast<double>(counters_.rounds)},
        {"paused", paused_ ? 1.0 : 0.0},
    };
    extra_.resize(std::size(extra));
    for (size_t i = 0; i < std::size(extra); ++i) {
      dds::SetString(extra_[i].name, extra[i].first);
      extra_[i].value = extra[i].second;
    }
    dds::Borrow(s.extra, extra_);
    stats_writer_.Write(s);
  }

  void Checkpoint() {
    if (settings_.checkpoint_path.empty()) return;
    try {
      SaveDiscriminatorCheckpoint(trainer_, version_, settings_.checkpoint_path);
      ++counters_.checkpoints;
    } catch (const Error& e) {
      spdlog::error("discriminator checkpoint failed: {}", e.what());
    }
    last_checkpoint_ = Clock::now();
  }

  void Resume(bool allow_fresh) {
    if (!runtime::ResumeFrom(settings_.checkpoint_path, "discriminator", allow_fresh, [&] {
          version_ = LoadDiscriminatorCheckpoint(trainer_, settings_.checkpoint_path);
        })) {
      return;
    }
    spdlog::info("resumed discriminator v{} ({} updates) from {}", version_, trainer_.updates(),
                 settings_.checkpoint_path);
  }

  dds::Node& node_;
  DiscriminatorSettings settings_;
  envs::EnvSpec env_;
  DiscriminatorTrainer trainer_;
  dds::RejectCounters rejects_;
  dds::Reader<dds::TrajectoryChunk> chunk_reader_;
  dds::Validator<dds::TrajectoryChunk> chunk_validator_;
  dds::Writer<dds::DiscriminatorWeights> weights_writer_;
  dds::Writer<dds::DiscriminatorStats> stats_writer_;
  runtime::ControlListener control_;
  runtime::Ticker stats_ticker_;
  runtime::RateMeter step_rate_;
  ServerCounters counters_;
  TrainReport last_report_;
  uint64_t version_ = 0, new_steps_ = 0;
  bool paused_ = false;
  Clock::time_point last_checkpoint_;
  std::vector<float> values_, mean_, var_;
  std::string layout_;
  std::vector<dds::NamedValue> extra_;
};

}  // namespace

void SaveDiscriminatorCheckpoint(const DiscriminatorTrainer& trainer, uint64_t version,
                                 const std::string& path) {
  SectionWriter w;
  w.PutU64("version", version);
  w.PutBytes("trainer", trainer.SaveState());
  w.WriteTo(path, file_kinds::kDiscriminatorCheckpoint);
}

uint64_t LoadDiscriminatorCheckpoint(DiscriminatorTrainer& trainer, const std::string& path) {
  const SectionReader r = SectionReader::ReadFile(path, file_kinds::kDiscriminatorCheckpoint);
  const uint64_t version = r.GetU64("version");
  trainer.LoadState(r.GetBytes("trainer"), path);
  return version;
}

ServerCounters RunDiscriminatorServer(dds::Node& node, const Config& config,
                                      const ServerOptions& options) {
  Server server(node, config, options);
  return server.Run();
}

}  // namespace apprentice::discriminator
