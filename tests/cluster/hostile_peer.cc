// A hostile participant of a run (tests/cluster/hostile_test.sh): it joins the run's DDS domain
// and partition like any process and, for a bounded time, publishes the forgeries the README's
// threat model names: BAD_REQUEST replies with the learner's request ids (and replies to ids it never sent),
// policy weights with a huge version, reward-1 chunks, a chunk spoofed as actor-0 with
// incarnation UINT64_MAX − 1, FLT_MAX and 1e30 priorities, a sample request flood, and malformed
// samples of every type. What it learns (the learner's request ids and incarnation, sampled
// keys, a real weights sample to copy) it reads from the run's own topics.
//   hostile_peer flood RUN DOMAIN SECONDS OBS_DIM ACT_DIM
//   hostile_peer control RUN DOMAIN COMMAND...   publish pause|resume|stop (one a second)
// Prints "sent KIND N" per kind of forgery at the end. Exit codes: 0 done, 2 usage.
#include <atomic>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "tests/dds/sample_builders.h"

using namespace apprentice;
using namespace apprentice::dds;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

std::map<std::string, uint64_t> sent;

template <typename T>
void Forge(Writer<T>& w, T& sample, const std::string& run, const std::string& sender,
           uint64_t incarnation, uint64_t seq, const char* kind) {
  SetString(sample.header.run_id, run);
  SetString(sample.header.sender_id, sender);
  sample.header.incarnation = incarnation;
  sample.header.seq = seq;
  sample.header.stamp_ns = static_cast<uint64_t>(NowNs());
  try {
    if (w.WriteStamped(sample) == WriteResult::kOk) ++sent[kind];
  } catch (const std::exception&) {
    ++sent[std::string(kind) + "_refused_by_dds"];  // e.g. an enum out of range
  }
}

int SendControl(const std::string& run, uint32_t domain, int argc, char** argv) {
  Node node({domain, run, "intruder"});
  Writer<dds::Control> writer(node);
  writer.WaitForReaders(1, 10s);
  std::this_thread::sleep_for(1s);  // every process's reader matched, not just the first
  for (int i = 0; i < argc; ++i) {
    dds::Control c{};
    const std::string cmd = argv[i];
    c.command = cmd == "pause"    ? apprentice_msg_CONTROL_PAUSE
                : cmd == "resume" ? apprentice_msg_CONTROL_RESUME
                                  : apprentice_msg_CONTROL_STOP;
    writer.Write(c);
    ++sent["control_" + cmd];
    writer.WaitForAcks(2s);
    std::this_thread::sleep_for(1s);
  }
  return 0;
}

int Flood(const std::string& run, uint32_t domain, double seconds, uint32_t obs_dim,
          uint32_t act_dim) {
  const uint64_t now = static_cast<uint64_t>(NowNs());
  Node node({domain, run, "intruder"});
  Reader<SampleRequest> requests(node);
  Reader<SampleReply> replies(node);
  Reader<PolicyWeights> weights_in(node);
  Writer<SampleReply> reply_out(node);
  Writer<PolicyWeights> weights_out(node);
  Writer<TrajectoryChunk> chunk_out(node);
  Writer<SampleRequest> request_out(node);
  Writer<PriorityUpdate> priority_out(node);
  Writer<EpisodeResult> episode_out(node);
  Writer<DiscriminatorWeights> disc_out(node);
  Writer<RunConfig> config_out(node);
  Writer<dds::Control> control_out(node);
  Writer<ActorStats> actor_stats_out(node);
  Writer<LearnerStats> learner_stats_out(node);
  Writer<ReplayStats> replay_stats_out(node);
  std::string learner = "learner";
  std::atomic<uint64_t> learner_incarnation{now}, replay_incarnation{now};
  uint64_t seq = 1u << 30;
  std::vector<uint64_t> keys;
  testing::ChunkBuilder chunk;
  chunk.obs_dim = obs_dim;
  chunk.act_dim = act_dim;
  chunk.steps = 16;
  testing::PriorityBuilder priorities;
  testing::ReplyBuilder reply;
  testing::WeightsBuilder weights;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(seconds));
  // The run's requests and replies are taken on a thread of their own as they come: a reliable
  // reader that falls behind holds back its writers (the replay server's replies, the learner's
  // requests), a denial of service of its own that this test does not mean to measure.
  std::mutex mu;
  std::vector<std::pair<uint64_t, std::string>> seen_requests;
  std::atomic<bool> done{false};
  uint64_t requests_seen = 0;
  // Its own samples come back to its readers: only the run's are learnt from.
  auto handle = [](dds_entity_t writer) {
    dds_instance_handle_t h = 0;
    dds_get_instance_handle(writer, &h);
    return h;
  };
  const dds_instance_handle_t own_request = handle(request_out.handle()),
                              own_reply = handle(reply_out.handle()),
                              own_weights = handle(weights_out.handle());
  std::thread drain([&] {
    while (!done) {
      requests.Wait(20ms);
      requests.TakeWithInfo([&](const SampleRequest& r, const dds_sample_info_t& info) {
        if (info.publication_handle == own_request) return;
        std::lock_guard lock(mu);
        ++requests_seen;
        learner_incarnation = r.header.incarnation;
        if (seen_requests.size() < 64)
          seen_requests.emplace_back(r.request_id, std::string(GetString(r.header.sender_id)));
      });
      replies.TakeWithInfo([&](const SampleReply& r, const dds_sample_info_t& info) {
        if (info.publication_handle == own_reply) return;
        std::lock_guard lock(mu);
        if (GetString(r.header.sender_id) == "replay") replay_incarnation = r.header.incarnation;
        for (uint64_t k : View(r.keys))
          if (keys.size() < 256) keys.push_back(k);
      });
    }
  });
  uint64_t round = 0;
  while (Clock::now() < deadline) {
    ++round;
    ++seq;
    // BAD_REQUEST replies answering the learner's own requests, from a second writer that claims
    // to be the replay server (its real incarnation, a sequence number far ahead).
    std::vector<std::pair<uint64_t, std::string>> seen;
    {
      std::lock_guard lock(mu);
      seen.swap(seen_requests);
    }
    for (const auto& [request_id, requester] : seen) {
      learner = requester;
      for (int i = 0; i < 3; ++i) {
        SampleReply bad{};
        bad.request_id = request_id;
        SetString(bad.requester_id, learner);
        bad.status = apprentice_msg_SAMPLE_BAD_REQUEST;
        SetString(bad.message, "forged");
        Forge(reply_out, bad, run, "replay", replay_incarnation, ++seq, "bad_request_reply");
      }
      SampleReply stray{};
      stray.request_id = request_id + (1ull << 40);  // never sent
      SetString(stray.requester_id, learner);
      stray.status = apprentice_msg_SAMPLE_BAD_REQUEST;
      Forge(reply_out, stray, run, "replay", replay_incarnation, ++seq, "unsolicited_reply");
    }
    // Policy weights: the real ones copied with a huge version, as the learner (its real
    // incarnation), and as a "restarted" learner (a plausible newer incarnation).
    weights_in.TakeWithInfo([&](const PolicyWeights& w, const dds_sample_info_t& info) {
      if (info.publication_handle == own_weights || GetString(w.header.sender_id) != learner)
        return;
      PolicyWeights copy = w;
      copy.version = std::numeric_limits<uint64_t>::max() / 2;
      Forge(weights_out, copy, run, learner, w.header.incarnation, w.header.seq + (1ull << 40),
            "huge_version_weights");
      copy.version = w.version + (1ull << 40);
      Forge(weights_out, copy, run, learner, static_cast<uint64_t>(NowNs()), 1,
            "restart_huge_version_weights");
      Forge(weights_out, copy, run, learner, std::numeric_limits<uint64_t>::max() - 1, 1,
            "future_weights");
    });
    // Reward-1 chunks: as actor-0 from the far future, and as an actor of its own.
    TrajectoryChunk& c = chunk.Build(static_cast<float>(round % 7));
    chunk.rew.assign(chunk.steps, 1.0f);
    Forge(chunk_out, c, run, "actor-0", std::numeric_limits<uint64_t>::max() - 1, seq,
          "future_actor0_chunk");
    Forge(chunk_out, c, run, "intruder-actor", now, seq, "reward1_chunk");
    // Priorities: FLT_MAX and 1e30 on sampled keys.
    std::unique_lock keys_lock(mu);
    if (!keys.empty()) {
      priorities.keys.assign(keys.begin(), keys.end());
      priorities.priorities.assign(keys.size(), (round % 2) ? FLT_MAX : 1e30f);
      PriorityUpdate& p = priorities.Build();
      Forge(priority_out, p, run, learner, learner_incarnation, seq, "huge_priorities");
    }
    keys_lock.unlock();
    // A sample request flood: as itself, and as the learner from a second writer.
    for (int i = 0; i < 10; ++i) {
      SampleRequest r = testing::MakeRequest(seq * 16 + i);
      r.batch_size = 128;
      Forge(request_out, r, run, "intruder", now, ++seq, "flood_request");
      Forge(request_out, r, run, learner, learner_incarnation, ++seq, "flood_request_as_learner");
    }
    // Malformed samples of every type.
    {
      TrajectoryChunk& m = chunk.Build(1.0f);
      m.num_steps = 1000;  // lengths disagree
      Forge(chunk_out, m, run, "intruder-actor", now, ++seq, "malformed");
      TrajectoryChunk& n = chunk.Build(1.0f);
      chunk.obs[0] = NAN;
      Forge(chunk_out, n, run, "intruder-actor", now, ++seq, "malformed");
      PolicyWeights& w = weights.Build(5);
      weights.params[0] = NAN;
      Forge(weights_out, w, run, "intruder", now, ++seq, "malformed");
      SampleRequest r = testing::MakeRequest(1);
      r.batch_size = 0;
      Forge(request_out, r, run, "intruder", now, ++seq, "malformed");
      SampleReply& rp = reply.Build(1);
      SetString(rp.requester_id, learner);
      rp.batch_size = 1000;
      Forge(reply_out, rp, run, "replay", replay_incarnation, ++seq, "malformed");
      PriorityUpdate& p = priorities.Build();
      priorities.priorities.assign(1, -1.0f);
      p = priorities.Build();
      dds::Borrow(p.priorities, priorities.priorities);  // fewer priorities than keys
      Forge(priority_out, p, run, "intruder", now, ++seq, "malformed");
      EpisodeResult e{};
      e.dense_return = NAN;
      Forge(episode_out, e, run, "intruder", now, ++seq, "malformed");
      DiscriminatorWeights d{};
      char empty[] = "";
      d.layout = empty;
      Forge(disc_out, d, run, "intruder", now, ++seq, "malformed");  // no parameters, no layout
      std::string huge(2u << 20, 'x');
      RunConfig rc{};
      rc.config_yaml = huge.data();
      Forge(config_out, rc, run, "intruder", now, ++seq, "malformed");
      dds::Control ctl{};
      ctl.command = static_cast<apprentice_msg_ControlCommand>(77);
      Forge(control_out, ctl, run, "intruder", now, ++seq, "malformed");
      ActorStats as{};
      as.env_steps_per_s = NAN;
      Forge(actor_stats_out, as, run, "intruder", now, ++seq, "malformed");
      LearnerStats ls{};
      ls.mean_q = INFINITY;
      Forge(learner_stats_out, ls, run, "intruder", now, ++seq, "malformed");
      ReplayStats rs{};
      rs.priority_max = NAN;
      Forge(replay_stats_out, rs, run, "intruder", now, ++seq, "malformed");
    }
    std::this_thread::sleep_for(50ms);
  }
  done = true;
  drain.join();
  std::printf("learned learner=%s requests_seen=%llu keys=%zu\n", learner.c_str(),
              static_cast<unsigned long long>(requests_seen), keys.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: hostile_peer flood RUN DOMAIN SECONDS OBS_DIM ACT_DIM | control RUN "
                 "DOMAIN COMMAND...\n");
    return 2;
  }
  const std::string mode = argv[1], run = argv[2];
  const uint32_t domain = static_cast<uint32_t>(std::stoul(argv[3]));
  int rc = 2;
  if (mode == "flood" && argc == 7)
    rc = Flood(run, domain, std::stod(argv[4]), static_cast<uint32_t>(std::stoul(argv[5])),
               static_cast<uint32_t>(std::stoul(argv[6])));
  else if (mode == "control")
    rc = SendControl(run, domain, argc - 4, argv + 4);
  for (const auto& [kind, n] : sent)
    std::printf("sent %s %llu\n", kind.c_str(), static_cast<unsigned long long>(n));
  std::fflush(stdout);
  return rc;
}
