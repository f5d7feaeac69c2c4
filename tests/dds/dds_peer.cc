// The second process of the DDS integration tests (dds_two_process_test):
//   dds_peer send-all RUN        publish one sample of every topic type, then wait for STOP
//   dds_peer receive-all RUN     exit 0 once a valid sample of every topic type arrived
//   dds_peer late-join RUN V     exit 0 if the newest policy weights (version V) arrive
//   dds_peer send-malformed RUN  publish malformed trajectory chunks between valid ones
// Exit codes: 0 ok, 1 timeout or wrong data, 2 usage.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/writer.h"
#include "tests/dds/sample_builders.h"

using namespace apprentice;
using namespace apprentice::dds;
using namespace std::chrono_literals;

namespace {

template <typename T>
bool WriteWhenMatched(Writer<T>& w, T& sample, int copies = 1) {
  if (!w.WaitForReaders(1, 10s)) {
    std::fprintf(stderr, "peer: no reader for %s\n", TopicTraits<T>::kName);
    return false;
  }
  for (int i = 0; i < copies; ++i) {
    w.Write(sample);
    if (copies > 1) std::this_thread::sleep_for(20ms);
  }
  return true;
}

int SendAll(const std::string& run) {
  Node node({0, run, "peer"});
  Writer<TrajectoryChunk> chunks(node);
  Writer<EpisodeResult> episodes(node);
  Writer<PolicyWeights> policy(node);
  Writer<DiscriminatorWeights> disc(node);
  Writer<SampleRequest> requests(node);
  Writer<SampleReply> replies(node);
  Writer<PriorityUpdate> priorities(node);
  Writer<RunConfig> run_config(node);
  Writer<Control> control(node);
  Writer<LearnerStats> learner_stats(node);
  Writer<ActorStats> actor_stats(node);
  Writer<ReplayStats> replay_stats(node);
  Writer<DiscriminatorStats> disc_stats(node);
  Reader<Control> stop(node, "apprentice_test_stop");

  testing::ChunkBuilder cb;
  testing::WeightsBuilder wb;
  testing::DiscriminatorWeightsBuilder db;
  testing::ReplyBuilder rb;
  testing::PriorityBuilder pb;
  auto request = testing::MakeRequest(5);
  auto episode = testing::MakeEpisode();
  auto command = testing::MakeControl(apprentice_msg_CONTROL_CHECKPOINT);
  std::string yaml = "task: hopper-sparse3\nalgorithm: ddpgfd\n";
  RunConfig rc{};
  rc.config_version = 1;
  rc.config_yaml = yaml.data();
  LearnerStats ls{};
  ls.updates = 100;
  ActorStats as{};
  as.env_steps = 200;
  ReplayStats rs{};
  rs.size = 300;
  DiscriminatorStats ds{};
  ds.version = 4;

  bool ok = WriteWhenMatched(chunks, cb.Build(1.0f, true)) && WriteWhenMatched(episodes, episode) &&
            WriteWhenMatched(policy, wb.Build(11)) && WriteWhenMatched(disc, db.Build(4)) &&
            WriteWhenMatched(requests, request) && WriteWhenMatched(replies, rb.Build(5)) &&
            WriteWhenMatched(priorities, pb.Build()) && WriteWhenMatched(run_config, rc) &&
            WriteWhenMatched(control, command) &&
            // Stats are best effort: send a few so one surely arrives.
            WriteWhenMatched(learner_stats, ls, 5) && WriteWhenMatched(actor_stats, as, 5) &&
            WriteWhenMatched(replay_stats, rs, 5) && WriteWhenMatched(disc_stats, ds, 5);
  if (!ok) return 1;
  // Stay until the test says it has everything (reliable data is retransmitted meanwhile).
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (stop.Wait(100ms) && stop.Take([](const Control&) {}) > 0) return 0;
  }
  return 1;
}

int ReceiveAll(const std::string& run) {
  Node node({0, run, "peer"});
  RejectCounters rejects;
  ValidationLimits limits;
  Reader<TrajectoryChunk> chunks(node);
  Reader<EpisodeResult> episodes(node);
  Reader<PolicyWeights> policy(node);
  Reader<DiscriminatorWeights> disc(node);
  Reader<SampleRequest> requests(node);
  Reader<SampleReply> replies(node);
  Reader<PriorityUpdate> priorities(node);
  Reader<RunConfig> run_config(node);
  Reader<Control> control(node);
  Reader<LearnerStats> learner_stats(node);
  Reader<ActorStats> actor_stats(node);
  Reader<ReplayStats> replay_stats(node);
  Reader<DiscriminatorStats> disc_stats(node);
  Validator<TrajectoryChunk> v_chunk(run, limits, &rejects);
  Validator<EpisodeResult> v_ep(run, limits, &rejects);
  Validator<PolicyWeights> v_pw(run, limits, &rejects);
  Validator<DiscriminatorWeights> v_dw(run, limits, &rejects);
  Validator<SampleRequest> v_req(run, limits, &rejects);
  Validator<SampleReply> v_rep(run, limits, &rejects);
  Validator<PriorityUpdate> v_pu(run, limits, &rejects);
  Validator<RunConfig> v_rc(run, limits, &rejects);
  Validator<Control> v_c(run, limits, &rejects);
  Validator<LearnerStats> v_ls(run, limits, &rejects);
  Validator<ActorStats> v_as(run, limits, &rejects);
  Validator<ReplayStats> v_rs(run, limits, &rejects);
  Validator<DiscriminatorStats> v_ds(run, limits, &rejects);
  bool got[13] = {};
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  auto all = [&] {
    for (bool g : got)
      if (!g) return false;
    return true;
  };
  while (!all() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(10ms);
    chunks.TakeValid(v_chunk, [&](const TrajectoryChunk& s) { got[0] = s.num_steps == 8 && s.dense_rewards._buffer[7] == 8.0f; });
    episodes.TakeValid(v_ep, [&](const EpisodeResult& s) { got[1] = s.dense_return == 812.5; });
    policy.TakeValid(v_pw, [&](const PolicyWeights& s) { got[2] = s.version == 11 && s.parameters._length == 1000; });
    disc.TakeValid(v_dw, [&](const DiscriminatorWeights& s) { got[3] = s.version == 4; });
    requests.TakeValid(v_req, [&](const SampleRequest& s) { got[4] = s.request_id == 5; });
    replies.TakeValid(v_rep, [&](const SampleReply& s) { got[5] = s.request_id == 5 && s.keys._buffer[1] == 20; });
    priorities.TakeValid(v_pu, [&](const PriorityUpdate& s) { got[6] = s.priorities._length == 3; });
    run_config.TakeValid(v_rc, [&](const RunConfig& s) { got[7] = std::strstr(s.config_yaml, "ddpgfd") != nullptr; });
    control.TakeValid(v_c, [&](const Control& s) { got[8] = s.command == apprentice_msg_CONTROL_CHECKPOINT; });
    learner_stats.TakeValid(v_ls, [&](const LearnerStats& s) { got[9] = s.updates == 100; });
    actor_stats.TakeValid(v_as, [&](const ActorStats& s) { got[10] = s.env_steps == 200; });
    replay_stats.TakeValid(v_rs, [&](const ReplayStats& s) { got[11] = s.size == 300; });
    disc_stats.TakeValid(v_ds, [&](const DiscriminatorStats& s) { got[12] = s.version == 4; });
  }
  for (int i = 0; i < 13; ++i)
    if (!got[i]) std::fprintf(stderr, "peer: topic %d never arrived\n", i);
  return all() && rejects.Total() == 0 ? 0 : 1;
}

int LateJoin(const std::string& run, uint64_t version) {
  Node node({0, run, "late-peer"});
  Reader<PolicyWeights> policy(node);
  const auto deadline = std::chrono::steady_clock::now() + 15s;
  uint64_t seen = 0;
  while (std::chrono::steady_clock::now() < deadline && seen == 0) {
    if (policy.Wait(200ms)) policy.Take([&](const PolicyWeights& w) { seen = w.version; });
  }
  std::fprintf(stderr, "late-peer: got version %llu\n", static_cast<unsigned long long>(seen));
  return seen == version ? 0 : 1;
}

int SendMalformed(const std::string& run) {
  Node node({0, run, "bad-peer"});
  Writer<TrajectoryChunk> chunks(node);
  Reader<Control> stop(node, "apprentice_test_stop");
  if (!chunks.WaitForReaders(1, 10s)) return 1;
  testing::ChunkBuilder cb;
  chunks.Write(cb.Build(1.0f));                 // valid
  auto& short_obs = cb.Build(2.0f);
  short_obs.observations._length -= 1;          // wrong length
  chunks.Write(short_obs);
  auto& nan = cb.Build(3.0f);
  cb.obs[5] = std::nanf("");                    // NaN
  chunks.Write(nan);
  auto& huge = cb.Build(4.0f);
  huge.num_steps = 0x7fffffff;                  // huge length field
  chunks.Write(huge);
  auto& foreign = cb.Build(5.0f);
  chunks.Write(foreign);                        // becomes the template for a forged run id
  dds::SetString(foreign.header.run_id, "some-other-run");
  foreign.header.seq = chunks.last_seq() + 1000;
  chunks.WriteStamped(foreign);                 // wrong run id
  auto& dup = cb.Build(6.0f);
  chunks.Write(dup);
  chunks.WriteStamped(dup);                     // duplicate sequence number
  chunks.Write(cb.Build(7.0f));                 // valid: the receiver must still be working
  chunks.WaitForAcks(5s);
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (std::chrono::steady_clock::now() < deadline)
    if (stop.Wait(100ms) && stop.Take([](const Control&) {}) > 0) return 0;
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: dds_peer send-all|receive-all|late-join|send-malformed RUN [VERSION]\n");
    return 2;
  }
  const std::string mode = argv[1], run = argv[2];
  try {
    if (mode == "send-all") return SendAll(run);
    if (mode == "receive-all") return ReceiveAll(run);
    if (mode == "late-join" && argc >= 4) return LateJoin(run, std::stoull(argv[3]));
    if (mode == "send-malformed") return SendMalformed(run);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "peer: %s\n", e.what());
    return 1;
  }
  return 2;
}
