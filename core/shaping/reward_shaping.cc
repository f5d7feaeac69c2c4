#include "core/shaping/reward_shaping.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"
#include "core/nets/losses.h"

namespace apprentice::shaping {
namespace {

[[noreturn]] void Bad(const Config& c, const std::string& key, const std::string& what) {
  throw Error(ErrorCode::kConfig, c.source() + ": field 'learner." + key + "': " + what);
}

}  // namespace

float NegLogDw(float expert_logit) { return nets::Softplus(expert_logit); }

void ShapeRewards(std::span<const float> rewards, std::span<const float> expert_logits,
                  const ShapingTerms& terms, std::span<float> out) {
  if (rewards.size() != expert_logits.size() || out.size() != rewards.size())
    throw Error(ErrorCode::kInvalidArgument,
                "ShapeRewards: " + std::to_string(rewards.size()) + " rewards, " +
                    std::to_string(expert_logits.size()) + " logits, " +
                    std::to_string(out.size()) + " outputs");
  const float w = terms.env_weight, lambda1 = terms.lambda1;
  for (size_t i = 0; i < rewards.size(); ++i) {
    const float bonus = lambda1 == 0.0f ? 0.0f : lambda1 * nets::Softplus(expert_logits[i]);
    out[i] = (w == 0.0f ? 0.0f : w * rewards[i]) + bonus;
  }
}

float Lambda1Schedule::Value(uint64_t t) const {
  if (kind == ScheduleKind::kConstant || steps == 0)
    return kind == ScheduleKind::kConstant ? initial : final_value;
  const double f = std::min(1.0, static_cast<double>(t) / static_cast<double>(steps));
  if (kind == ScheduleKind::kLinear)
    return static_cast<float>(initial + (final_value - initial) * f);
  return static_cast<float>(initial * std::pow(static_cast<double>(final_value) / initial, f));
}

const char* ScheduleKindName(ScheduleKind kind) {
  switch (kind) {
    case ScheduleKind::kConstant:
      return "constant";
    case ScheduleKind::kLinear:
      return "linear";
    case ScheduleKind::kExponential:
      return "exponential";
  }
  return "?";
}

ShapingSettings ReadShapingSettings(const Config& l, float default_lambda1,
                                    float default_env_weight) {
  ShapingSettings s;
  s.lambda1.initial = l.Get<float>("shaping.lambda1", default_lambda1, {"λ1 of POfD: r' = w_env·r − λ1·log D(s,a) (pofd-*/gail default it)", 0});
  const std::string kind = l.Get<std::string>("shaping.schedule", "constant", {"λ1 schedule over env steps: constant | linear | exponential"});
  if (kind == "constant") {
    s.lambda1.kind = ScheduleKind::kConstant;
  } else if (kind == "linear") {
    s.lambda1.kind = ScheduleKind::kLinear;
  } else if (kind == "exponential") {
    s.lambda1.kind = ScheduleKind::kExponential;
  } else {
    Bad(l, "shaping.schedule", "'" + kind + "' is not one of constant, linear, exponential");
  }
  s.lambda1.final_value = l.Get<float>("shaping.lambda1_final", s.lambda1.initial, {"λ1 at the end of the schedule (default: lambda1)", 0});
  s.lambda1.steps = l.Get<uint64_t>("shaping.schedule_steps", 1000000, {"env steps from lambda1 to lambda1_final"});
  s.env_weight = l.Get<float>("shaping.env_reward_weight", default_env_weight, {"w_env: weight of the environment reward"});
  if (!(s.lambda1.initial >= 0.0f) || !std::isfinite(s.lambda1.initial))
    Bad(l, "shaping.lambda1", "must be finite and >= 0");
  if (!(s.lambda1.final_value >= 0.0f) || !std::isfinite(s.lambda1.final_value))
    Bad(l, "shaping.lambda1_final", "must be finite and >= 0");
  if (s.lambda1.kind == ScheduleKind::kExponential &&
      (s.lambda1.initial <= 0 || s.lambda1.final_value <= 0))
    Bad(l, "shaping.schedule", "exponential needs lambda1 > 0 and lambda1_final > 0");
  if (s.lambda1.kind != ScheduleKind::kConstant && s.lambda1.steps == 0)
    Bad(l, "shaping.schedule_steps", "must be > 0 for a schedule");
  if (!std::isfinite(s.env_weight)) Bad(l, "shaping.env_reward_weight", "must be finite");
  return s;
}

ShapingSettings ReadShapingSettingsFor(const Config& config) {
  const std::string algorithm = config.Get<std::string>("algorithm", "");
  float lambda1 = 0.0f, env_weight = 1.0f;
  if (algorithm == "pofd-ppo" || algorithm == "pofd-trpo") lambda1 = 0.1f;
  if (algorithm == "gail") {
    lambda1 = 1.0f;
    env_weight = 0.0f;
  }
  return ReadShapingSettings(config.Section("learner"), lambda1, env_weight);
}

}  // namespace apprentice::shaping
