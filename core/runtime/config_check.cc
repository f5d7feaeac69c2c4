#include "core/runtime/config_check.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <sstream>

#include "core/common/error.h"
#include "core/dds/validation.h"

namespace apprentice::runtime {
namespace {

bool InSections(const std::string& key, const std::vector<std::string>& sections) {
  if (sections.empty()) return true;
  for (const std::string& s : sections)
    if (key == s || key.rfind(s + ".", 0) == 0) return true;
  return false;
}

// The read key closest to `key` within a third of its length, or "".
std::string Closest(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, key.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const size_t d = EditDistance(key, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

std::string RangeText(const KeySpec& s) {
  std::ostringstream out;
  if (s.min && s.max)
    out << "[" << *s.min << ", " << *s.max << "]";
  else if (s.min)
    out << ">= " << *s.min;
  else if (s.max)
    out << "<= " << *s.max;
  return out.str();
}

}  // namespace

const std::vector<std::string>& KnownSections() {
  static const std::vector<std::string> sections = {
      "run",   "dds",       "task",   "algorithm", "demos",         "policy",
      "actor", "evaluator", "replay", "learner",   "discriminator", "budget"};
  return sections;
}

void RejectUnknownSections(const Config& config) {
  std::vector<std::string> errors;
  for (const std::string& key : config.TopLevelKeys()) {
    const auto& known = KnownSections();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    const std::string near = Closest(key, known);
    errors.push_back("unknown section '" + key + "'" +
                     (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  if (errors.empty()) return;
  std::string text = config.source() + ": ";
  for (size_t i = 0; i < errors.size(); ++i) text += (i ? "; " : "") + errors[i];
  throw Error(ErrorCode::kConfig, text);
}

void RejectUnreadKeys(const Config& config, const std::vector<std::string>& sections,
                      const std::vector<ForeignKeys>& foreign) {
  const KeyLog& log = config.key_log();
  const std::vector<std::string> read = log.Keys();
  std::vector<std::string> errors;
  for (const std::string& key : config.LeafKeys(sections)) {
    if (log.WasRead(key)) continue;
    std::string error;
    for (const ForeignKeys& f : foreign) {
      if (std::find(f.keys.begin(), f.keys.end(), key) != f.keys.end()) {
        error = "field '" + key + "' belongs to " + f.reader + ", not to this algorithm";
        break;
      }
    }
    if (error.empty()) {
      std::vector<std::string> same_section;
      const std::string top = key.substr(0, key.find('.'));
      for (const std::string& r : read)
        if (r.rfind(top + ".", 0) == 0 || r == top) same_section.push_back(r);
      const std::string near = Closest(key, same_section);
      error =
          "unknown field '" + key + "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)");
    }
    errors.push_back(error);
  }
  if (errors.empty()) return;
  std::string text = config.source() + ": ";
  for (size_t i = 0; i < errors.size(); ++i) text += (i ? "; " : "") + errors[i];
  throw Error(ErrorCode::kConfig, text);
}

std::string DescribeKeys(const KeyLog& log, const std::vector<std::string>& sections) {
  std::ostringstream out;
  out << "| key | type | default | range | meaning |\n|---|---|---|---|---|\n";
  for (const KeySpec& s : log.Specs()) {
    if (!InSections(s.key, sections)) continue;
    std::string def = s.required ? "(required)" : s.default_value;
    if (def.empty()) def = "\"\"";
    out << "| `" << s.key << "` | " << s.type << " | " << def << " | " << RangeText(s) << " | "
        << s.doc << " |\n";
  }
  return out.str();
}

SharedSettings ReadSharedSettings(const Config& config) {
  SharedSettings s;
  s.run_name = config.Get<std::string>(
      "run.name", KeyDoc{"the run: its DDS partition and its folder runs/<name>/"});
  s.run_dir = config.Get<std::string>("run.dir", "runs/" + s.run_name,
                                      KeyDoc{"logs, stats and checkpoints of the run"});
  s.seed = config.Get<uint64_t>(
      "run.seed", 1, KeyDoc{"seed of every process's randomness (actors add their index)"});
  s.domain = config.Get<uint32_t>("dds.domain", 0,
                                  KeyDoc{"DDS domain; trajectory chunks use domain + 1", 0, 231});
  s.demos_path = config.Get<std::string>(
      "demos.path", "",
      KeyDoc{"demonstrations (HDF5, D4RL layout) for replay, learner, discriminator"});
  s.demo_episodes = config.Get<int>(
      "demos.episodes", 0, KeyDoc{"use only the first N episodes of demos.path (0: all)", 0});
  s.budget_env_steps = config.Get<uint64_t>(
      "budget.env_steps", 0,
      KeyDoc{"the launcher stops the run after this many env steps (0: no limit)"});
  s.budget_wall_s = config.Get<double>(
      "budget.wall_s", 0,
      KeyDoc{"the launcher stops the run after this many seconds (0: no limit)", 0});
  s.target_metric = config.Get<std::string>(
      "budget.target.metric", "",
      KeyDoc{"the launcher stops the run early once this evaluation figure (eval_return or "
             "eval_success; \"\": never) has held budget.target.value"});
  if (!s.target_metric.empty() && s.target_metric != "eval_return" &&
      s.target_metric != "eval_success")
    throw Error(ErrorCode::kConfig, config.source() + ": field 'budget.target.metric': '" +
                                        s.target_metric +
                                        "' is not one of \"\", eval_return, eval_success");
  s.target_value = config.Get<double>(
      "budget.target.value", 0, KeyDoc{"the level budget.target.metric must reach (at least)"});
  s.target_rounds = config.Get<int>(
      "budget.target.rounds", 3,
      KeyDoc{"consecutive evaluation readings at or above the target before the run stops", 1});
  const DdsTrust trust = ReadDdsTrust(config);
  s.learner_id = trust.learner_id;
  s.replay_id = trust.replay_id;
  return s;
}

DdsTrust ReadDdsTrust(const Config& config) {
  DdsTrust t;
  t.learner_id = config.Get<std::string>(
      "dds.learner_id", t.learner_id,
      KeyDoc{"sender id of the run's learner: actors take weights, the replay server sample "
             "requests only from it (\"\": anyone)"});
  t.replay_id = config.Get<std::string>(
      "dds.replay_id", t.replay_id,
      KeyDoc{"sender id of the run's replay server: the learner takes sample replies only from it "
             "(\"\": anyone)"});
  t.max_clock_skew_s = config.Get<double>(
      "dds.max_clock_skew_s", t.max_clock_skew_s,
      KeyDoc{"samples whose sender started later than now + this are rejected (clock skew "
             "between hosts)",
             1, 86400});
  dds::SetMaxClockSkew(std::chrono::nanoseconds(static_cast<int64_t>(t.max_clock_skew_s * 1e9)));
  return t;
}

void WarnIfUntrusted(const std::string& sender_id, const std::string& trusted_id, const char* role,
                     const char* key, const char* ignored) {
  if (trusted_id.empty() || trusted_id == sender_id) return;
  spdlog::warn("this {} is '{}' but {} is '{}': {} (start it with --id {})", role, sender_id, key,
               trusted_id, ignored, trusted_id);
}

}  // namespace apprentice::runtime
