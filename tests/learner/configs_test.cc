// Every experiment config of the off-policy learners parses, and its sections agree: the
// replay's dims are the task's, the learner samples a table the replay enables, the request fits
// the table's bounds, the stated updates-per-env-step is the replay's ratio, and a config with
// POfD-shaped rewards is one the discriminator server accepts.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/envs/registry.h"
#include "core/policy/policy_config.h"
#include "discriminator_server/settings.h"
#include "learner/ddpgfd/settings.h"
#include "replay_server/replay_service.h"

namespace apprentice::learner {
namespace {

TEST(Configs, OffPolicyExperimentsAreConsistent) {
  const char* root = std::getenv("APPRENTICE_SOURCE_DIR");
  ASSERT_NE(root, nullptr);
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(root) / "configs")) {
    if (entry.path().extension() != ".yaml") continue;
    const Config config = Config::LoadFile(entry.path().string());
    if (!ddpgfd::IsDdpgFamily(config.Get<std::string>("algorithm", ""))) continue;
    SCOPED_TRACE(entry.path().string());
    const ddpgfd::DdpgfdSettings s = ddpgfd::ReadDdpgfdSettings(config);
    const envs::EnvSpec spec = envs::MakeEnv(config.Get<std::string>("task.name"), config.Section("task"))->spec();
    policy::ReadPolicyConfig(config, spec);
    const replay::ReplayServiceConfig r = replay::ReplayServiceConfigFrom(config);
    EXPECT_EQ(r.obs_dim, static_cast<uint32_t>(spec.obs_dim));
    EXPECT_EQ(r.act_dim, static_cast<uint32_t>(spec.act_dim));
    const replay::TableOptions* table = nullptr;
    for (const auto& t : r.tables)
      if (t.name == s.table) table = &t;
    ASSERT_NE(table, nullptr) << "learner.table " << s.table << " is not enabled in replay.tables";
    EXPECT_LE(s.batch_size, table->max_batch_size);
    EXPECT_LE(s.n_step + 1, table->max_sequence_length);
    if (s.updates_per_env_step > 0 && table->rate_limiter.samples_per_insert > 0)
      EXPECT_NEAR(table->rate_limiter.samples_per_insert / s.batch_size, s.updates_per_env_step, 1e-6);
    if (s.pretrain_steps > 0 || s.min_demo_fraction > 0) EXPECT_FALSE(r.demos_path.empty());
    if (config.Has("demos.path")) EXPECT_EQ(config.Get<std::string>("demos.path"), r.demos_path);
    // POfD-shaped rewards: the discriminator server must accept the same file (demos, network).
    if (s.shaping.uses_discriminator()) discriminator::ReadDiscriminatorSettings(config);
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

}  // namespace
}  // namespace apprentice::learner
