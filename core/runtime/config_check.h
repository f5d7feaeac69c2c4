// Strict configs: after a process's settings readers ran, every field of the sections it owns
// must have been read by one of them. A typo ("learner.batch_szie") or a key of the other
// algorithm family must stop the run with exit 2, not fall back to a default.
#pragma once

#include <string>
#include <vector>

#include "core/common/config.h"

namespace apprentice::runtime {

// The top-level sections of a run config. Anything else at the top level is an error.
const std::vector<std::string>& KnownSections();

// Keys another reader would have read (e.g. the on-policy learner's), with who reads them, so
// a key meant for that reader gets an error that says so.
struct ForeignKeys {
  std::string reader;  // "the on-policy learners (pofd-ppo, ...)"
  std::vector<std::string> keys;
};

// Throws Error(kConfig) listing every leaf field under `sections` that no reader of `config`
// read, each with the closest key that was read ("did you mean ...?"), naming the file.
void RejectUnreadKeys(const Config& config, const std::vector<std::string>& sections,
                      const std::vector<ForeignKeys>& foreign = {});

// Throws Error(kConfig) for a top-level key outside KnownSections().
void RejectUnknownSections(const Config& config);

// The keys read under `sections` (all when empty) as a Markdown table: key, type, default,
// range, meaning. What --describe-config prints.
std::string DescribeKeys(const KeyLog& log, const std::vector<std::string>& sections);

// The settings every process of a run shares (run.*, dds.*, demos.*, budget.*), declared once.
struct SharedSettings {
  std::string run_name;
  std::string run_dir;
  uint64_t seed = 1;
  uint32_t domain = 0;
  std::string demos_path;
  int demo_episodes = 0;
  uint64_t budget_env_steps = 0;
  double budget_wall_s = 0;
  // The launcher also stops once the evaluation's `metric` (eval_return or eval_success; empty:
  // never) has been at least `value` in `rounds` consecutive evaluation readings.
  std::string target_metric;
  double target_value = 0;
  int target_rounds = 3;
  std::string learner_id;  // dds.learner_id, dds.replay_id: see DdsTrust
  std::string replay_id;
};
SharedSettings ReadSharedSettings(const Config& config);

// Whom a process believes without DDS Security (README, Security): the sender ids of the run's
// learner and replay server, and the clock skew tolerated in incarnations.
struct DdsTrust {
  std::string learner_id = "learner";
  std::string replay_id = "replay";
  double max_clock_skew_s = 300;
};
// Reads dds.learner_id, dds.replay_id and dds.max_clock_skew_s, and sets the process-wide clock
// skew bound of header validation (dds::SetMaxClockSkew).
DdsTrust ReadDdsTrust(const Config& config);

// Warns when a process that others trust by sender id runs under another id: `trusted_id` is
// the configured one (dds.learner_id or dds.replay_id; "" trusts anyone), `role` names the
// process ("learner"), `key` the config key and `ignored` what the others will then ignore.
void WarnIfUntrusted(const std::string& sender_id, const std::string& trusted_id, const char* role,
                     const char* key, const char* ignored);

}  // namespace apprentice::runtime
