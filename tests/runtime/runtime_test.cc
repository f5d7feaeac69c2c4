#include <gtest/gtest.h>

#include <functional>
#include <thread>

#include "core/common/error.h"
#include "core/dds/sequence.h"
#include "core/dds/writer.h"
#include "core/runtime/config_check.h"
#include "core/runtime/control_listener.h"
#include "core/runtime/process_options.h"
#include "core/runtime/run_config_channel.h"
#include "tests/common/config_error.h"
#include "tests/common/log_capture.h"
#include "tests/common/subprocess.h"

namespace apprentice::runtime {
namespace {

using namespace std::chrono_literals;

TEST(ProcessOptionsTest, CommandLineOverridesTheFile) {
  CommonOptions o;
  o.overrides = {"learner.batch=64"};
  o.run_name = "my-run";
  o.domain = 7;
  Config c = Config::FromString("run: {name: file-run}\nlearner: {batch: 256}\n", "x.yaml");
  ApplyCommandLine(o, c);
  EXPECT_EQ(RunName(c), "my-run");
  EXPECT_EQ(DomainId(c), 7u);
  EXPECT_EQ(c.Get<int>("learner.batch"), 64);
  EXPECT_EQ(SenderId(o, "actor").rfind("actor-", 0), 0u);
  o.id = "actor-3";
  EXPECT_EQ(SenderId(o, "actor"), "actor-3");
  Config bad = Config::FromString("run: {name: ''}\ndds: {domain: 999}\n", "bad.yaml");
  EXPECT_THROW(RunName(bad), Error);
  EXPECT_THROW(DomainId(bad), Error);
}

TEST(ControlListenerTest, DeliversOnlyCommandsForThisProcess) {
  const std::string run = apprentice::testing::UniqueRunId("control");
  dds::Node node({0, run, "actor-1"});
  ControlListener listener(node, "actor");
  dds::Writer<dds::Control> writer(node);
  ASSERT_TRUE(writer.WaitForReaders(1, 5s));
  auto send = [&](apprentice_msg_ControlCommand cmd, const char* target) {
    dds::Control c{};
    c.command = cmd;
    dds::SetString(c.target, target);
    writer.Write(c);
  };
  send(apprentice_msg_CONTROL_PAUSE, "");
  send(apprentice_msg_CONTROL_CHECKPOINT, "learner");  // not for an actor
  send(apprentice_msg_CONTROL_RESUME, "actor");
  send(apprentice_msg_CONTROL_STOP, "actor-1");
  std::vector<Command> got;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (got.size() < 3 && std::chrono::steady_clock::now() < deadline) {
    for (auto c : listener.Poll()) got.push_back(c);
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(got, (std::vector<Command>{Command::kPause, Command::kResume, Command::kStop}));
}

TEST(RunConfigChannelTest, LateJoinerReadsTheConfig) {
  const std::string run = apprentice::testing::UniqueRunId("runcfg");
  dds::Node node({0, run, "learner"});
  RunConfigPublisher publisher(node);
  publisher.Publish(Config::FromString("task: hopper-sparse3\nlearner: {lr: 0.001}\n", "exp.yaml"));
  dds::Node remote({0, run, "actor-9"});
  auto config = WaitForRunConfig(remote, 5s);
  ASSERT_TRUE(config);
  EXPECT_EQ(config->Get<std::string>("task"), "hopper-sparse3");
  EXPECT_DOUBLE_EQ(config->Get<double>("learner.lr"), 0.001);
  dds::Node elsewhere({0, run + "-other", "actor"});
  EXPECT_FALSE(WaitForRunConfig(elsewhere, 300ms));
}

TEST(ConfigCheckTest, UnreadFieldsAreRejectedWithTheClosestKey) {
  const Config c = Config::FromString(
      "learner: {batch_size: 64, batch_szie: 32, lambda2: 0.1, shaping: {lamda1: 0.2}}\nactor: "
      "{envs: 2}\n",
      "cfg.yaml");
  const Config l = c.Section("learner");
  l.Get<int>("batch_size", 256);
  l.Get<float>("shaping.lambda1", 0.0f);
  const std::string e = apprentice::testing::ConfigErrorOf([&] {
    RejectUnreadKeys(c, {"learner"}, {{"the on-policy learners", {"learner.lambda2"}}});
  });
  EXPECT_NE(e.find("cfg.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown field 'learner.batch_szie' (did you mean 'learner.batch_size'?)"),
            std::string::npos)
      << e;
  EXPECT_NE(
      e.find("unknown field 'learner.shaping.lamda1' (did you mean 'learner.shaping.lambda1'?)"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find("'learner.lambda2' belongs to the on-policy learners"), std::string::npos) << e;
  // Sections this process does not own are left to their readers.
  EXPECT_EQ(e.find("actor.envs"), std::string::npos) << e;
}

TEST(ConfigCheckTest, EveryFieldReadPassesAndUnknownSectionsFail) {
  const Config c =
      Config::FromString("run: {name: r, seed: 3}\nbudget: {env_steps: 10}\n", "cfg.yaml");
  const SharedSettings s = ReadSharedSettings(c);
  EXPECT_EQ(s.seed, 3u);
  EXPECT_EQ(s.budget_env_steps, 10u);
  EXPECT_NO_THROW(RejectUnreadKeys(c, {"run", "budget"}));
  EXPECT_NO_THROW(RejectUnknownSections(c));
  const Config bad = Config::FromString("run: {name: r}\nlearnr: {batch_size: 3}\n", "cfg.yaml");
  EXPECT_NE(apprentice::testing::ConfigErrorOf([&] {
              RejectUnknownSections(bad);
            }).find("unknown section 'learnr' (did you mean 'learner'?)"),
            std::string::npos);
}

TEST(ConfigCheckTest, WarnsWhenATrustedProcessRunsUnderAnotherId) {
  {
    apprentice::testing::LogCapture log;
    runtime::WarnIfUntrusted("learner-2", "learner", "learner", "dds.learner_id",
                             "actors will ignore its weights");
    EXPECT_NE(log.text().find("this learner is 'learner-2' but dds.learner_id is 'learner': "
                              "actors will ignore its weights (start it with --id learner)"),
              std::string::npos)
        << log.text();
  }
  apprentice::testing::LogCapture log;
  runtime::WarnIfUntrusted("learner", "learner", "learner", "dds.learner_id", "-");
  runtime::WarnIfUntrusted("anyone", "", "learner", "dds.learner_id", "-");
  EXPECT_EQ(log.text(), "") << "the trusted id itself, or trust in anyone, is no reason to warn";
}

TEST(ConfigCheckTest, DescribeListsDeclaredKeys) {
  const Config c = Config::FromString("run: {name: r}\n", "cfg.yaml");
  ReadSharedSettings(c);
  const std::string table = DescribeKeys(c.key_log(), {"budget"});
  EXPECT_NE(table.find("| `budget.env_steps` | non-negative integer | 0 |"), std::string::npos)
      << table;
  EXPECT_EQ(table.find("run.name"), std::string::npos) << table;
}

}  // namespace
}  // namespace apprentice::runtime
