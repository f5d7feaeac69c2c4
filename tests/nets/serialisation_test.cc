// Weights round trip through FlatWeights; a mismatched layout, hash or length is rejected.
#include "core/nets/serialisation.h"

#include <gtest/gtest.h>

#include "core/common/config.h"
#include "core/common/error.h"
#include "core/nets/deterministic_policy.h"
#include "core/nets/gaussian_policy.h"
#include "tests/nets/gradient_check.h"

namespace apprentice::nets {
namespace {

DeterministicPolicySpec Spec(int width) {
  return {.obs_dim = 11, .act_dim = 3, .hidden = {width, width}};
}

TEST(SerialisationTest, LayoutTextAndHash) {
  DeterministicPolicy pi(Spec(4), 1);
  const Layout& layout = pi.parameters().layout();
  EXPECT_EQ(layout.ToString(),
            "pi.l0.w 4x11\npi.l0.b 4x1\npi.l1.w 4x4\npi.l1.b 4x1\npi.l2.w 3x4\npi.l2.b 3x1\n");
  EXPECT_EQ(layout.Hash(), Fnv1a64(layout.ToString()));
  EXPECT_NE(layout.Hash(), DeterministicPolicy(Spec(5), 1).parameters().layout().Hash());
  Layout dup;
  dup.Add("a", 1, 1);
  EXPECT_THROW(dup.Add("a", 2, 1), Error);
  EXPECT_THROW(dup.Add("b", 0, 1), Error);
}

TEST(SerialisationTest, RoundTripReproducesTheNetwork) {
  GaussianPolicy source({.obs_dim = 11, .act_dim = 3, .output_init_scale = 1.0f}, 1);
  source.parameters().tensor(source.parameters().layout().tensors().size() - 1).setConstant(-0.7f);
  GaussianPolicy copy({.obs_dim = 11, .act_dim = 3, .output_init_scale = 1.0f}, 2);
  const FlatWeights w = ExportWeights(source.parameters());
  EXPECT_EQ(static_cast<int64_t>(w.values.size()), source.parameters().size());
  ImportWeights(w, copy.parameters());
  std::mt19937_64 rng(3);
  const Matrix obs = testing::RandomMatrix(11, 5, rng);
  source.Forward(obs);
  copy.Forward(obs);
  EXPECT_EQ(source.mean(), copy.mean());
  EXPECT_EQ(source.log_std(), copy.log_std());
  EXPECT_FLOAT_EQ(copy.log_std()(2, 4), -0.7f);
}

TEST(SerialisationTest, MismatchedLayoutIsRejectedNamingBoth) {
  DeterministicPolicy wide(Spec(8), 1), narrow(Spec(4), 1);
  const FlatWeights w = ExportWeights(wide.parameters());
  try {
    ImportWeights(w, narrow.parameters());
    FAIL() << "loaded weights of another layout";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kLayoutMismatch);
    const std::string what = e.what();
    EXPECT_NE(what.find("pi.l0.w 4x11"), std::string::npos) << what;  // expected layout
    EXPECT_NE(what.find("pi.l0.w 8x11"), std::string::npos) << what;  // received layout
  }
}

TEST(SerialisationTest, WrongHashOrLengthIsRejected) {
  DeterministicPolicy pi(Spec(4), 1);
  FlatWeights w = ExportWeights(pi.parameters());
  FlatWeights bad_hash = w;
  bad_hash.layout_hash ^= 1;
  EXPECT_THROW(ImportWeights(bad_hash, pi.parameters()), Error);
  FlatWeights short_values = w;
  short_values.values.pop_back();
  EXPECT_THROW(ImportWeights(short_values, pi.parameters()), Error);
  try {
    ImportWeights("", w.layout_hash, std::span<const float>(w.values).first(10), pi.parameters(),
                  "PolicyWeights sample");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kLayoutMismatch);
    EXPECT_NE(std::string(e.what()).find("PolicyWeights sample"), std::string::npos);
  }
  // Without layout text the hash and length suffice.
  w.values[0] = 42.0f;
  ImportWeights("", w.layout_hash, w.values, pi.parameters());
  EXPECT_EQ(pi.parameters().values()(0), 42.0f);
  EXPECT_THROW(pi.parameters().SetValues(short_values.values), Error);
}

}  // namespace
}  // namespace apprentice::nets
