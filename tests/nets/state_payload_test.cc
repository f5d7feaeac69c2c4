// Weights, optimiser and normaliser state round trip through one payload, in order, and a
// payload cut short is reported as corrupt rather than read past its end.
#include "core/nets/state_payload.h"

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace apprentice::nets {
namespace {

// A 2 × 3 weight matrix with distinct values.
Parameters SmallNet() {
  Layout layout;
  layout.Add("w", 2, 3);
  Parameters p(layout);
  for (int i = 0; i < 6; ++i) p.values()(i) = 0.5f * static_cast<float>(i) - 1.0f;
  return p;
}

TEST(StatePayloadTest, WeightsOptimiserAndNormaliserRoundTripInOrder) {
  Parameters p = SmallNet();
  Adam adam(p.layout(), {.learning_rate = 0.01f});
  p.grads().setConstant(0.25f);
  adam.Step(p);
  const NormaliserState norm{{0.5f, 1.0f}, {2.0f, 3.0f}, 7.0};
  PayloadWriter w;
  PutWeights(w, p);
  PutOptimiserState(w, adam.SaveState());
  PutNormaliserState(w, norm);

  PayloadReader r(w.str(), "mem");
  const FlatWeights weights = GetWeights(r);
  const OptimiserState opt = GetOptimiserState(r);
  const NormaliserState got = GetNormaliserState(r);
  EXPECT_TRUE(r.done());
  const FlatWeights expected = ExportWeights(p);
  EXPECT_EQ(weights.layout, expected.layout);
  EXPECT_EQ(weights.layout_hash, expected.layout_hash);
  EXPECT_EQ(weights.values, expected.values);
  const OptimiserState saved = adam.SaveState();
  EXPECT_EQ(opt.kind, saved.kind);
  EXPECT_EQ(opt.layout, saved.layout);
  EXPECT_EQ(opt.layout_hash, saved.layout_hash);
  EXPECT_EQ(opt.step, saved.step);
  EXPECT_EQ(opt.values, saved.values);
  EXPECT_EQ(got.mean, norm.mean);
  EXPECT_EQ(got.var, norm.var);
  EXPECT_EQ(got.count, norm.count);
}

TEST(StatePayloadTest, ATruncatedPayloadIsCorrupt) {
  PayloadWriter w;
  PutOptimiserState(w, Adam(SmallNet().layout(), {}).SaveState());
  const std::string cut = w.str().substr(0, w.str().size() - 3);
  PayloadReader r(cut, "mem");
  EXPECT_THROW(GetOptimiserState(r), Error);
}

}  // namespace
}  // namespace apprentice::nets
