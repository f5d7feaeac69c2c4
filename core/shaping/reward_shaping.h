// POfD's reward rewriting (Kang et al. 2018, eq. 7 and Algorithm 1):
//   r'(s, a) = w_env · r(s, a) − λ1 · log D_w(s, a)
// with w_env = 1 for POfD (0 for GAIL, whose reward is −log D_w alone) and λ1 = 0 for PPO/TRPO.
//
// Which probability is D_w. nets::Discriminator outputs the logit l of P(expert | s, a): it is
// trained with expert pairs labelled 1 and policy pairs labelled 0 (nets::DiscriminatorLoss),
// as the seed's text says. Eq. 6 is maximised over w, and that maximum puts D_w → 1 on POLICY
// pairs and → 0 on expert pairs (E_π[log D_w] + E_E[log(1 − D_w)]); only with that D_w does
// −λ1·log D_w reward the agent for pairs that look like the demonstrations. So here
//   D_w = 1 − σ(l) = σ(−l),   −log D_w = −log σ(−l) = softplus(l),
// i.e. the bonus is softplus of the expert logit (= softplus(−logit of D_w)), computed without
// overflow for any finite logit: softplus(1e30) = 1e30, softplus(−1e30) = 0. Taking σ(l) itself
// as D_w would pay the agent for LEAVING the demonstrations; tests/shaping checks the direction.
//
// The bonus is ≥ 0, so it also acts as a survival bonus (a known property of −log D rewards).
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "core/common/config.h"

namespace apprentice::shaping {

// −log D_w(s, a) for the discriminator's expert logit l: softplus(l), never overflowing.
float NegLogDw(float expert_logit);

struct ShapingTerms {
  float env_weight = 1.0f;  // w_env: 1 POfD, 0 GAIL
  float lambda1 = 0.0f;     // λ1 ≥ 0
};

// out[i] = w_env · rewards[i] + λ1 · softplus(expert_logits[i]), for a whole batch. out may alias
// rewards. Throws Error(kInvalidArgument) when the lengths differ. O(n), no allocation.
void ShapeRewards(std::span<const float> rewards, std::span<const float> expert_logits,
                  const ShapingTerms& terms, std::span<float> out);

// An optional schedule for λ1 over a progress count t (env steps or learner iterations; the
// caller says which):
//   constant     λ1(t) = initial
//   linear       λ1(t) = initial + (final − initial) · min(1, t / steps)
//   exponential  λ1(t) = initial · (final / initial)^min(1, t / steps)   (initial, final > 0)
enum class ScheduleKind { kConstant, kLinear, kExponential };

struct Lambda1Schedule {
  ScheduleKind kind = ScheduleKind::kConstant;
  float initial = 0.0f;
  float final_value = 0.0f;
  uint64_t steps = 0;
  float Value(uint64_t t) const;
};

// The shaping part of a learner section (learner.shaping.*):
//   shaping.lambda1            λ1 at the start [default_lambda1]
//   shaping.schedule           constant | linear | exponential [constant]
//   shaping.lambda1_final      λ1 at the end of the schedule [lambda1]
//   shaping.schedule_steps     length of the schedule, in env steps [1000000]
//   shaping.env_reward_weight  w_env [default_env_weight]
struct ShapingSettings {
  Lambda1Schedule lambda1;
  float env_weight = 1.0f;
  ShapingTerms At(uint64_t t) const { return {env_weight, lambda1.Value(t)}; }
  bool uses_discriminator() const {
    return lambda1.initial > 0.0f ||
           (lambda1.kind != ScheduleKind::kConstant && lambda1.final_value > 0.0f);
  }
};

// learner: the learner section (keys as above, relative to it). Throws Error(kConfig) naming the
// field on a bad value (negative λ1, unknown schedule, exponential with a zero end).
ShapingSettings ReadShapingSettings(const Config& learner, float default_lambda1 = 0.0f,
                                    float default_env_weight = 1.0f);

// ReadShapingSettings of config's learner section with the defaults of config's algorithm:
// pofd-ppo / pofd-trpo λ1 = 0.1 (POfD's value), gail λ1 = 1 with w_env = 0, every other
// algorithm λ1 = 0 (no shaping unless asked for).
ShapingSettings ReadShapingSettingsFor(const Config& config);

const char* ScheduleKindName(ScheduleKind kind);

}  // namespace apprentice::shaping
