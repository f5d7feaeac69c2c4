// Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/) with the project's
// own writers, so every seed is a valid file or sample and the fuzzer starts deep in each
// decoder:  apprentice_fuzz_corpus OUT_DIR
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "core/demos/writer.h"
#include "core/policy/policy_file.h"
#include "learner/checkpoint_file.h"
#include "replay_server/checkpoint.h"
#include "tests/dds/sample_builders.h"
#include "tests/fuzz/fuzz_util.h"
#include "tests/fuzz/sample_codec.h"
#include "tests/replay/test_util.h"

namespace fs = std::filesystem;
using namespace apprentice;

namespace {

fs::path out_dir;

void Seed(const std::string& target, const std::string& name, const std::string& bytes) {
  fs::create_directories(out_dir / target);
  fuzz::WriteFile(out_dir / target / name, bytes);
}

void Configs() {
  Seed("fuzz_config", "plain.yaml",
       "algorithm: ddpgfd\nenv: {name: hopper, sparse: false}\nreplay:\n  capacity: 100000\n"
       "  alpha: 0.6\n  tables: [prioritized, uniform]\nlearner: {hidden: [256, 256], lr: 1e-3}\n");
  Seed("fuzz_config", "anchors.yaml",
       "base: &b {a: 1, b: [1, 2, 3]}\nderived:\n  <<: *b\n  c: \"text\"\n  d: ~\n  e: true\n"
       "list:\n  - {x: 1}\n  - [2, 3]\n");
  Seed("fuzz_config", "overrides.yaml",
       std::string("replay: {capacity: 10}\n") + '\0' + "replay.capacity=20\nnew.key=[1, 2]\nx=");
}

void Demos() {
  const fs::path tmp = fuzz::ScratchDir() / "demos.h5";
  demos::WriteDataset(tmp.string(), replay::testing::MakeDemos(3, 2, 2, 4));
  Seed("fuzz_demos_reader", "small.h5", fuzz::ReadFile(tmp));
  demos::WriteDataset(tmp.string(), replay::testing::MakeDemos(1, 1, 1, 3, false));
  Seed("fuzz_demos_reader", "timeouts.h5", fuzz::ReadFile(tmp));
}

void LearnerCheckpoint() {
  learner::CheckpointWriter w;
  w.PutU64("step", 1234);
  w.PutF64("rate", 0.5);
  w.PutString("algorithm", "ddpgfd");
  w.PutFloats("values", std::vector<float>{1, 2, 3});
  nets::OptimiserState opt;
  opt.kind = "adam";
  opt.layout = "pi.l0.w[2x3] pi.l0.b[2]";
  opt.layout_hash = 77;
  opt.step = 5;
  opt.values.assign(16, 0.25f);
  w.PutOptimiser("actor", opt);
  w.PutNormaliser("actor", nets::NormaliserState{{0.f, 1.f}, {1.f, 2.f}, 10});
  const fs::path tmp = fuzz::ScratchDir() / "learner.ckpt";
  w.WriteTo(tmp.string());
  const std::string file = fuzz::ReadFile(tmp);
  Seed("fuzz_learner_checkpoint", "raw", "\x01" + file);
  // Framed form: u32 section count · sections (the target adds header and checksum).
  Seed("fuzz_learner_checkpoint", "framed", std::string(1, '\0') + fuzz::SectionsOf(file));
}

void Policy() {
  policy::PolicySnapshot s;
  s.version = 9;
  s.algorithm = "ddpg";
  s.layout = "pi.l0.w[2x3] pi.l0.b[2]";
  s.layout_hash = 42;
  s.values.assign(8, 0.5f);
  s.obs_stats = nets::NormaliserState{{0.f, 1.f, 2.f}, {1.f, 1.f, 1.f}, 3};
  const fs::path tmp = fuzz::ScratchDir() / "policy.snapshot";
  policy::SavePolicySnapshot(tmp.string(), s);
  const std::string file = fuzz::ReadFile(tmp);
  Seed("fuzz_policy_file", "raw", "\x01" + file);
  Seed("fuzz_policy_file", "framed", std::string(1, '\0') + fuzz::SectionsOf(file));
}

// The archive of fuzz_replay_checkpoint.cc: { u8 kind · u8 name length · name · u32 length ·
// bytes }, kind 1 manifest payload, 2 demos payload, 3 one journal record payload.
void ArchiveEntry(std::string& out, uint8_t kind, const std::string& name,
                  const std::string& bytes) {
  out.push_back(static_cast<char>(kind));
  out.push_back(static_cast<char>(name.size()));
  out += name;
  fuzz::Append<uint32_t>(out, static_cast<uint32_t>(bytes.size()));
  out += bytes;
}

std::string ArchiveOf(const fs::path& manifest) {
  std::string out;
  ArchiveEntry(out, 1, "", fuzz::Unframe(fuzz::ReadFile(manifest), "tables").at(0));
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(manifest.string() + ".journal"))
    files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    const bool demos = f.extension() == ".demos";
    for (const std::string& payload : fuzz::Unframe(fuzz::ReadFile(f), demos ? "rows" : "changes"))
      ArchiveEntry(out, demos ? 2 : 3, f.filename().string(), payload);
  }
  return out;
}

void ReplayCheckpoint() {
  using namespace std::chrono_literals;
  replay::TableOptions o;
  o.obs_dim = 2;
  o.act_dim = 1;
  o.capacity = 16;
  o.max_chunk_steps = 8;
  o.beta_anneal_batches = 0;
  const auto demo_rows = replay::testing::MakeDemos(2, 1, 1, 3);
  replay::Table table(o, &demo_rows);
  const fs::path dir = fuzz::ScratchDir() / "replay";
  fs::remove_all(dir);
  const fs::path path = dir / "replay.ckpt";
  replay::CheckpointStore store(path.string());
  auto chunk =
      replay::testing::MakeChunk(2, 1, 4, 0.0f, true, {{3, replay::step_flags::kTruncated}});
  table.Insert(chunk.view(), 10ms);
  store.Write({&table});
  Seed("fuzz_replay_checkpoint", "full", ArchiveOf(path));
  auto more = replay::testing::MakeChunk(2, 1, 3, 10.0f, false);
  table.Insert(more.view(), 10ms);
  const uint64_t keys[] = {3, 4};
  const float priorities[] = {0.5f, 2.0f};
  table.UpdatePriorities(keys, priorities);
  store.Write({&table});
  Seed("fuzz_replay_checkpoint", "incremental", ArchiveOf(path));
}

template <typename T>
void Sample(unsigned topic, const std::string& name, T sample) {
  dds::SetString(sample.header.run_id, "fuzz-run");
  dds::SetString(sample.header.sender_id, "actor-0");
  sample.header.incarnation = 1;
  sample.header.seq = 1;
  Seed("fuzz_dds_validation", name, fuzz::EncodeSample(topic, sample));
}

void DdsSamples() {
  testing::ChunkBuilder chunk;
  chunk.steps = 4;
  Sample(0, "chunk", chunk.Build(0.0f, true));
  Sample(1, "episode", testing::MakeEpisode());
  testing::WeightsBuilder weights;
  Sample(2, "weights", weights.Build(3, 16));
  testing::DiscriminatorWeightsBuilder disc;
  Sample(3, "discriminator_weights", disc.Build(2));
  Sample(4, "request", testing::MakeRequest(5));
  testing::ReplyBuilder reply;
  Sample(5, "reply", reply.Build(5));
  testing::PriorityBuilder priorities;
  Sample(6, "priorities", priorities.Build());
  dds::RunConfig rc{};
  char yaml[] = "algorithm: ddpgfd\n";
  rc.config_yaml = yaml;
  Sample(7, "run_config", rc);
  Sample(8, "control", testing::MakeControl(apprentice_msg_CONTROL_PAUSE));
  std::vector<dds::NamedValue> extra(2);
  dds::SetString(extra[0].name, "a");
  extra[1].value = 2;
  dds::LearnerStats ls{};
  dds::Borrow(ls.extra, extra);
  Sample(9, "learner_stats", ls);
  dds::ActorStats as{};
  dds::Borrow(as.extra, extra);
  Sample(10, "actor_stats", as);
  dds::ReplayStats rs{};
  dds::Borrow(rs.rejects, extra);
  Sample(11, "replay_stats", rs);
  dds::DiscriminatorStats ds{};
  Sample(12, "discriminator_stats", ds);
  dds::ReplayLimiterCounts lc{};
  dds::SetString(lc.table, "prioritized");
  lc.shards = 2;
  Sample(13, "replay_limiter", lc);

  // The chunk validation target's own layout (fuzz_chunk_validation.cc).
  const auto& c = chunk.chunk;
  std::string in;
  for (uint32_t v : {c.obs_dim, c.act_dim, c.num_steps, 64u}) fuzz::Append(in, v);
  fuzz::Append<uint8_t>(in, 0);
  for (uint32_t v : {c.obs_dim, c.act_dim}) fuzz::Append(in, v);
  auto seq = [&](const auto& s) {
    fuzz::Append<uint32_t>(in, s._length);
    in.append(reinterpret_cast<const char*>(s._buffer), size_t{s._length} * sizeof(*s._buffer));
  };
  seq(c.observations);
  seq(c.actions);
  seq(c.rewards);
  seq(c.dense_rewards);
  seq(c.behaviour_log_probs);
  seq(c.step_flags);
  seq(c.boundary_steps);
  seq(c.boundary_next_observations);
  Seed("fuzz_chunk_validation", "chunk", in);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: apprentice_fuzz_corpus OUT_DIR\n";
    return 2;
  }
  out_dir = argv[1];
  Configs();
  Demos();
  LearnerCheckpoint();
  Policy();
  ReplayCheckpoint();
  DdsSamples();
  return 0;
}
