// A fake learner process for the replay end-to-end tests. Writes "key=value" lines to --out and
// exits 0 when every check held (1 otherwise), so the test can assert on the figures.
//   not-ready: one request before the table reached its minimum size; expects NOT_READY.
//   sample:    batches of 256 × 11 checked row by row against tests/replay/fake_data.h (streams
//              of --stream-steps per actor, --envs each); then one key's priority is raised to
//              1e4 and its share of later draws measured; malformed requests get BAD_REQUEST
//              and a malformed priority update is sent for the server to reject.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "tests/replay/fake_data.h"

using namespace apprentice;
using namespace std::chrono_literals;
namespace fake = replay::fake;

namespace {

struct Reply {
  apprentice_msg_SampleStatus status{};
  std::string message;
  uint32_t batch = 0, seq = 0, od = 0, ad = 0;
  std::vector<uint64_t> keys;
  std::vector<float> probs, weights;
  std::vector<uint8_t> is_demo, flags;
  std::vector<uint32_t> lengths;
  std::vector<float> obs, act, rew, dense;
};

template <typename T, typename S>
std::vector<T> Copy(const S& seq) {
  auto v = dds::View(seq);
  return std::vector<T>(v.begin(), v.end());
}

class Learner {
 public:
  Learner(dds::Node& node) : node_(node), requests_(node), replies_(node), updates_(node) {}

  bool Connect() {
    return requests_.WaitForReaders(1, 20s) && updates_.WaitForReaders(1, 20s) && WaitForWriter();
  }

  std::optional<Reply> Request(uint32_t batch, uint32_t seq, uint32_t timeout_ms) {
    dds::SampleRequest req{};
    req.request_id = ++next_id_;
    dds::SetString(req.table, "prioritized");
    req.batch_size = batch;
    req.sequence_length = seq;
    req.timeout_ms = timeout_ms;
    requests_.Write(req);
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    // A request the server dropped gets no reply: e.g. one sent before the server saw the
    // previous fake learner (the same sender id, pinned) leave. Sent again after the server's
    // hold time and 3 s more, as the learner's sample client gives a lost request up.
    const auto resend_every = std::chrono::milliseconds(timeout_ms) + 3s;
    auto resend_at = std::chrono::steady_clock::now() + resend_every;
    std::optional<Reply> got;
    while (!got && std::chrono::steady_clock::now() < deadline) {
      if (std::chrono::steady_clock::now() >= resend_at) {
        requests_.Write(req);
        resend_at += resend_every;
      }
      if (!replies_.Wait(100ms)) continue;
      replies_.Take([&](const dds::SampleReply& s) {
        if (s.request_id != req.request_id || dds::GetString(s.requester_id) != node_.sender_id()) {
          return;
        }
        Reply r;
        r.status = s.status;
        r.message = std::string(dds::GetString(s.message));
        r.batch = s.batch_size;
        r.seq = s.sequence_length;
        r.od = s.obs_dim;
        r.ad = s.act_dim;
        r.keys = Copy<uint64_t>(s.keys);
        r.probs = Copy<float>(s.probabilities);
        r.weights = Copy<float>(s.importance_weights);
        r.is_demo = Copy<uint8_t>(s.is_demo);
        r.flags = Copy<uint8_t>(s.step_flags);
        r.lengths = Copy<uint32_t>(s.lengths);
        r.obs = Copy<float>(s.observations);
        r.act = Copy<float>(s.actions);
        r.rew = Copy<float>(s.rewards);
        r.dense = Copy<float>(s.dense_rewards);
        got = std::move(r);
      });
    }
    return got;
  }

  void Update(std::vector<uint64_t> keys, std::vector<float> priorities) {
    dds::PriorityUpdate up{};
    dds::SetString(up.table, "prioritized");
    dds::Borrow(up.keys, keys);
    dds::Borrow(up.priorities, priorities);
    updates_.Write(up);
    updates_.WaitForAcks(5s);
  }

 private:
  bool WaitForWriter() {
    const auto deadline = std::chrono::steady_clock::now() + 20s;
    while (replies_.MatchedWriters() < 1) {
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(5ms);
    }
    return true;
  }

  dds::Node& node_;
  dds::Writer<dds::SampleRequest> requests_;
  dds::Reader<dds::SampleReply> replies_;
  dds::Writer<dds::PriorityUpdate> updates_;
  uint64_t next_id_ = 0;
};

// Checks sequence b of r against the synthetic streams; "" when it matches.
std::string CheckSequence(const Reply& r, uint32_t b, const std::vector<uint64_t>& stream_steps,
                          uint32_t envs) {
  const uint32_t L = r.seq, n = L - 1, od = r.od, ad = r.ad;
  const float* obs = r.obs.data() + size_t{b} * L * od;
  const float* act = r.act.data() + size_t{b} * n * ad;
  const float* rew = r.rew.data() + size_t{b} * n;
  const float* dense = r.dense.data() + size_t{b} * n;
  const uint8_t* flags = r.flags.data() + size_t{b} * n;
  std::ostringstream why;
  why << "key " << r.keys[b] << ": ";
  const auto tag = static_cast<uint32_t>(obs[0]);
  const uint32_t actor = tag / 100, env = tag % 100;
  if (obs[0] != static_cast<float>(tag) || actor >= stream_steps.size() || env >= envs ||
      obs[1] < 0) {
    why << "row 0 is no stored step (" << obs[0] << ", " << obs[1] << ")";
    return why.str();
  }
  const auto g0 = static_cast<uint64_t>(obs[1]);
  const uint64_t to_end = fake::kEpisodeLength - g0 % fake::kEpisodeLength;
  const uint64_t expected_len = std::min<uint64_t>({n, to_end, stream_steps[actor] - g0});
  if (r.lengths[b] != expected_len) {
    why << "length " << r.lengths[b] << ", expected " << expected_len << " (step " << g0 << ")";
    return why.str();
  }
  if (r.is_demo[b] != 0) return why.str() + "marked as a demonstration";
  if (!(r.probs[b] > 0.0f) || !(r.weights[b] > 0.0f && r.weights[b] <= 1.0f)) {
    return why.str() + "probability or importance weight out of range";
  }
  std::vector<float> want(od);
  for (uint32_t k = 0; k < L; ++k) {
    const uint64_t g = g0 + k;
    if (k < expected_len) {
      for (uint32_t j = 0; j < ad; ++j) {
        if (act[k * ad + j] != static_cast<float>(g) + 0.5f + j) return why.str() + "action";
      }
      if (rew[k] != static_cast<float>(g) / 4.0f || dense[k] != -static_cast<float>(g)) {
        return why.str() + "reward";
      }
      if (flags[k] != fake::Flags(g)) {
        why << "flags " << int(flags[k]) << " at row " << k << ", expected " << int(fake::Flags(g));
        return why.str();
      }
    } else if (k < n) {
      if (act[k * ad] != 0.0f || rew[k] != 0.0f || flags[k] != 0) return why.str() + "padding";
    }
    if (k <= expected_len) {
      if (k == expected_len && k > 0 && fake::EndsEpisode(g - 1)) {
        fake::FinalObservation(actor, env, g - 1, od, want.data());
      } else {
        fake::Observation(actor, env, g, od, want.data());
      }
      for (uint32_t j = 0; j < od; ++j) {
        if (obs[k * od + j] != want[j]) {
          why << "observation row " << k << " [" << j << "] = " << obs[k * od + j] << ", expected "
              << want[j];
          return why.str();
        }
      }
    } else if (obs[k * od] != 0.0f || obs[k * od + 1] != 0.0f) {
      return why.str() + "observation padding";
    }
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"replay_fake_learner"};
  std::string run, id = "learner-0", mode = "sample", out_path;
  std::vector<uint64_t> stream_steps;
  uint32_t envs = 2, batches = 20;
  uint64_t demo_count = 0;
  app.add_option("--run", run)->required();
  app.add_option("--id", id);
  app.add_option("--mode", mode)->check(CLI::IsMember({"not-ready", "sample"}));
  app.add_option("--out", out_path)->required();
  app.add_option("--stream-steps", stream_steps, "steps per stream, one figure per actor");
  app.add_option("--envs", envs);
  app.add_option("--batches", batches);
  app.add_option("--demo-count", demo_count, "keys below it are demonstrations");
  CLI11_PARSE(app, argc, argv);
  std::map<std::string, std::string> result;
  bool ok = true;
  auto fail = [&](const std::string& what) {
    if (ok) result["error"] = what;
    ok = false;
  };
  try {
    dds::Node node({0, run, id});
    Learner learner(node);
    if (!learner.Connect()) throw std::runtime_error("no replay server matched");
    if (mode == "not-ready") {
      const auto r = learner.Request(16, 2, 200);
      if (!r) throw std::runtime_error("no reply (silence)");
      result["status"] = r->status == apprentice_msg_SAMPLE_NOT_READY ? "NOT_READY"
                         : r->status == apprentice_msg_SAMPLE_OK      ? "OK"
                                                                      : "OTHER";
      result["message"] = r->message;
      if (r->status != apprentice_msg_SAMPLE_NOT_READY) fail("expected NOT_READY");
    } else {
      uint64_t sequences = 0, content_errors = 0, demo_sequences = 0;
      std::optional<uint64_t> hot;
      float hot_tag = 0, hot_step = 0;
      for (uint32_t i = 0; i < batches; ++i) {
        const auto r = learner.Request(256, 11, 2000);
        if (!r) throw std::runtime_error("no reply (silence)");
        if (r->status != apprentice_msg_SAMPLE_OK) {
          fail("batch " + std::to_string(i) + ": " + r->message);
          break;
        }
        if (r->batch != 256 || r->seq != 11 || r->keys.size() != 256) fail("batch shape");
        for (uint32_t b = 0; b < r->batch; ++b) {
          ++sequences;
          if (r->is_demo[b] != 0) {  // demos: checked by key range only
            ++demo_sequences;
            if (r->keys[b] >= demo_count)
              fail("key " + std::to_string(r->keys[b]) + " marked demo");
            continue;
          }
          if (r->keys[b] < demo_count) fail("demo key not marked as a demonstration");
          const std::string e = CheckSequence(*r, b, stream_steps, envs);
          if (!e.empty()) {
            ++content_errors;
            fail(e);
          }
        }
        for (uint32_t b = 0; b < r->batch && !hot; ++b) {
          if (r->is_demo[b] != 0) continue;
          hot = r->keys[b];
          hot_tag = r->obs[size_t{b} * r->seq * r->od];
          hot_step = r->obs[size_t{b} * r->seq * r->od + 1];
        }
      }
      result["sequences"] = std::to_string(sequences);
      result["content_errors"] = std::to_string(content_errors);
      result["demo_sequences"] = std::to_string(demo_sequences);
      if (!hot) throw std::runtime_error("no batch sampled");
      // Raise one key's priority; the server applies it asynchronously, so wait until it shows.
      learner.Update({*hot}, {1e4f});
      learner.Update({*hot, *hot + 1}, {1.0f});  // keys and priorities differ in length: rejected
      uint64_t draws = 0, hits = 0, wrong_content = 0;
      const auto deadline = std::chrono::steady_clock::now() + 10s;
      bool applied = false;
      uint32_t measured = 0;
      while (measured < 10 && std::chrono::steady_clock::now() < deadline) {
        const auto r = learner.Request(256, 11, 2000);
        if (!r || r->status != apprentice_msg_SAMPLE_OK) continue;
        uint64_t h = 0;
        for (uint32_t b = 0; b < r->batch; ++b) {
          if (r->keys[b] != *hot) continue;  // (demo keys never equal it: hot is an agent key)
          ++h;
          if (r->obs[size_t{b} * 11 * r->od] != hot_tag ||
              r->obs[size_t{b} * 11 * r->od + 1] != hot_step) {
            ++wrong_content;
          }
        }
        if (!applied && h < 10) continue;  // not applied yet (1 in 2000 before the update)
        applied = true;
        hits += h;
        draws += r->batch;
        ++measured;
      }
      result["hot_key"] = std::to_string(*hot);
      result["hot_hits"] = std::to_string(hits);
      result["hot_draws"] = std::to_string(draws);
      result["hot_wrong_content"] = std::to_string(wrong_content);
      if (!applied) fail("priority update never took effect");
      if (wrong_content > 0) fail("the hot key returned other content");
      // Malformed requests: each gets an answer, BAD_REQUEST.
      int bad_ok = 0;
      for (auto [batch, seq] : {std::pair<uint32_t, uint32_t>{5000, 11}, {16, 1}}) {
        const auto r = learner.Request(batch, seq, 100);
        if (r && r->status == apprentice_msg_SAMPLE_BAD_REQUEST) ++bad_ok;
      }
      result["bad_requests_answered"] = std::to_string(bad_ok);
      if (bad_ok != 2) fail("malformed requests not answered BAD_REQUEST");
    }
  } catch (const std::exception& e) {
    fail(e.what());
  }
  result["ok"] = ok ? "1" : "0";
  std::ofstream out(out_path);
  for (const auto& [k, v] : result) out << k << "=" << v << "\n";
  return ok ? 0 : 1;
}
