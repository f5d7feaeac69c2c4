// A participant of the DDS Security tests (tests/dds/security_test.sh). Its DDS Security
// identity comes from the environment ($APPRENTICE_DDS_SECURITY, $APPRENTICE_DDS_IDENTITY), or
// none, like any process of a run:
//   security_peer pub RUN ID TOPICS SECONDS       write every topic of TOPICS 10 times a second
//   security_peer sub RUN ID TOPICS SECONDS [--until-trusted]
//                                                 count what arrives per topic and sender; with
//                                                 --until-trusted exit 0 as soon as every topic
//                                                 had a sample from a sender named "trusted*"
// TOPICS: "all" or a comma list of chunk, episodes, weights, disc_weights, request, reply,
// priority, run_config, control, learner_stats, actor_stats, replay_stats, disc_stats.
// Prints "open TOPIC" or "denied TOPIC: why" per endpoint as it is made, and at exit (also on
// SIGTERM) "received TOPIC SENDER COUNT" per topic and sender. Exit codes: 0 ok, 1 timeout (with
// --until-trusted) or failure, 2 usage.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/dds/node.h"
#include "core/dds/reader.h"
#include "core/dds/writer.h"
#include "tests/dds/sample_builders.h"

using namespace apprentice;
using namespace apprentice::dds;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> terminated{false};
extern "C" void OnTerm(int) { terminated = true; }

struct Endpoint {
  std::string name;
  bool open = false;
  std::map<std::string, int> received;  // by sender id
  virtual ~Endpoint() = default;
  virtual void Open(Node& node, bool publish) = 0;
  virtual void Write() = 0;
  virtual void Take() = 0;
  bool HeardTrusted() const {
    for (const auto& [sender, n] : received)
      if (sender.rfind("trusted", 0) == 0 && n > 0) return true;
    return false;
  }
};

template <typename T>
struct TopicEndpoint : Endpoint {
  std::function<T()> make;  // a fresh sample (its sequences point into builders that outlive it)
  std::unique_ptr<Writer<T>> writer;
  std::unique_ptr<Reader<T>> reader;
  TopicEndpoint(std::string n, std::function<T()> m) : make(std::move(m)) { name = std::move(n); }
  void Open(Node& node, bool publish) override {
    try {
      if (publish)
        writer = std::make_unique<Writer<T>>(node);
      else
        reader = std::make_unique<Reader<T>>(node);
      open = true;
      std::printf("open %s\n", name.c_str());
    } catch (const std::exception& e) {
      std::printf("denied %s: %s\n", name.c_str(), e.what());
    }
    std::fflush(stdout);
  }
  void Write() override {
    if (!writer) return;
    T sample = make();
    writer->Write(sample);
  }
  void Take() override {
    if (!reader) return;
    reader->Take([&](const T& s) { ++received[std::string(GetString(s.header.sender_id))]; });
  }
};

struct Samples {
  testing::ChunkBuilder chunk;
  testing::WeightsBuilder weights;
  testing::DiscriminatorWeightsBuilder disc;
  testing::ReplyBuilder reply;
  testing::PriorityBuilder priority;
  std::string yaml = "task: hopper-sparse3\nalgorithm: ddpgfd\n";
};

std::vector<std::unique_ptr<Endpoint>> AllTopics(Samples& s) {
  std::vector<std::unique_ptr<Endpoint>> t;
  auto add = [&t](auto* endpoint) { t.emplace_back(endpoint); };
  add(new TopicEndpoint<TrajectoryChunk>("chunk", [&s] { return s.chunk.Build(1.0f); }));
  add(new TopicEndpoint<EpisodeResult>("episodes", [] { return testing::MakeEpisode(); }));
  add(new TopicEndpoint<PolicyWeights>("weights", [&s] { return s.weights.Build(11); }));
  add(new TopicEndpoint<DiscriminatorWeights>("disc_weights", [&s] { return s.disc.Build(4); }));
  add(new TopicEndpoint<SampleRequest>("request", [] { return testing::MakeRequest(5); }));
  add(new TopicEndpoint<SampleReply>("reply", [&s] { return s.reply.Build(5); }));
  add(new TopicEndpoint<PriorityUpdate>("priority", [&s] { return s.priority.Build(); }));
  add(new TopicEndpoint<RunConfig>("run_config", [&s] {
    RunConfig rc{};
    rc.config_version = 1;
    rc.config_yaml = s.yaml.data();
    return rc;
  }));
  add(new TopicEndpoint<Control>(
      "control", [] { return testing::MakeControl(apprentice_msg_CONTROL_CHECKPOINT); }));
  add(new TopicEndpoint<LearnerStats>("learner_stats", [] { return LearnerStats{}; }));
  add(new TopicEndpoint<ActorStats>("actor_stats", [] { return ActorStats{}; }));
  add(new TopicEndpoint<ReplayStats>("replay_stats", [] { return ReplayStats{}; }));
  add(new TopicEndpoint<DiscriminatorStats>("disc_stats", [] { return DiscriminatorStats{}; }));
  return t;
}

int Run(bool publish, const std::string& run, const std::string& id, const std::string& topics,
        double seconds, bool until_trusted) {
  Samples samples;
  std::vector<std::unique_ptr<Endpoint>> all = AllTopics(samples), chosen;
  std::stringstream list(topics);
  for (std::string name; std::getline(list, name, ',');) {
    bool found = false;
    for (auto& e : all)
      if (e && (topics == "all" || e->name == name)) {
        chosen.push_back(std::move(e));
        found = true;
      }
    if (!found && topics != "all") {
      std::fprintf(stderr, "security_peer: unknown topic '%s'\n", name.c_str());
      return 2;
    }
  }
  Node node({0, run, id});
  for (auto& e : chosen) e->Open(node, publish);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  bool done = false;
  while (!done && !terminated && std::chrono::steady_clock::now() < deadline) {
    for (auto& e : chosen) publish ? e->Write() : e->Take();
    if (until_trusted) {
      done = true;
      for (auto& e : chosen) done = done && e->open && e->HeardTrusted();
    }
    std::this_thread::sleep_for(publish ? 100ms : 20ms);
  }
  for (auto& e : chosen)
    for (const auto& [sender, n] : e->received)
      std::printf("received %s %s %d\n", e->name.c_str(), sender.c_str(), n);
  std::fflush(stdout);
  return until_trusted && !done ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 6) {
    std::fprintf(stderr, "usage: security_peer pub|sub RUN ID TOPICS SECONDS [--until-trusted]\n");
    return 2;
  }
  const std::string mode = argv[1];
  if (mode != "pub" && mode != "sub") return 2;
  std::signal(SIGTERM, OnTerm);
  const bool until = argc > 6 && std::string(argv[6]) == "--until-trusted";
  try {
    return Run(mode == "pub", argv[2], argv[3], argv[4], std::stod(argv[5]), until);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "security_peer: %s\n", e.what());
    return 1;
  }
}
