// The training hot loop must not allocate: after one warm-up update at a fixed batch size, DDPG
// and PPO updates make no heap allocation. This binary is linked with -Wl,--wrap=malloc, which
// catches malloc calls from apprentice_nets' objects (including the Eigen code inlined there);
// operator new is replaced to catch the rest. OpenBLAS's own buffers are outside both (it
// allocates them once).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/nets/critic.h"
#include "core/nets/deterministic_policy.h"
#include "core/nets/gaussian_policy.h"
#include "core/nets/losses.h"
#include "core/nets/normaliser.h"
#include "core/nets/optimiser.h"
#include "tests/nets/gradient_check.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

extern "C" void* __real_malloc(std::size_t size);
extern "C" void* __wrap_malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(size);
}

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace apprentice::nets {
namespace {

using testing::RandomMatrix;

TEST(AllocationTest, DdpgUpdateDoesNotAllocate) {
  const int obs = 11, act = 3, batch = 64;
  DeterministicPolicy actor({.obs_dim = obs, .act_dim = act, .hidden = {32, 32}}, 1);
  DeterministicPolicy actor_target = actor;
  QCritic critic({.obs_dim = obs, .act_dim = act, .hidden = {32, 32}}, 2);
  QCritic critic_target = critic;
  Adam actor_opt(actor.parameters().layout(), {});
  Adam critic_opt(critic.parameters().layout(), {.weight_decay = 1e-4f});
  RunningNormaliser normaliser(obs);
  std::mt19937_64 rng(3);
  const Matrix raw = RandomMatrix(obs, batch, rng), raw2 = RandomMatrix(obs, batch, rng);
  const Matrix a = RandomMatrix(act, batch, rng);
  const RowVector r = RandomMatrix(1, batch, rng), w = RowVector::Ones(batch);
  const RowVector dq_actor = RowVector::Constant(batch, -1.0f / batch);
  Matrix s, s2;
  RowVector y, dq;
  normaliser.Update(raw);  // Update copies the batch to double: not part of the counted loop
  auto hot = [&] {
    normaliser.Normalise(raw, s);
    normaliser.Normalise(raw2, s2);
    y = r + 0.99f * critic_target.Forward(s2, actor_target.Forward(s2));
    WeightedMseLoss(critic.Forward(s, a), y, w, dq);
    critic.parameters().ZeroGrad();
    critic.Backward(dq, GradMode::kParams);
    AddL2Regularisation(critic.parameters(), 1e-5f);
    ClipGradNorm(critic.parameters(), 10.0f);
    critic_opt.Step(critic.parameters());
    critic.Forward(s, actor.Forward(s));
    const Matrix& da = critic.Backward(dq_actor, GradMode::kInputOnly);
    actor.parameters().ZeroGrad();
    actor.Backward(da);
    actor_opt.Step(actor.parameters());
    PolyakUpdate(actor.parameters(), actor_target.parameters(), 0.005f);
    PolyakUpdate(critic.parameters(), critic_target.parameters(), 0.005f);
  };
  hot();
  const long before = g_allocations.load();
  for (int i = 0; i < 3; ++i) hot();
  EXPECT_EQ(g_allocations.load() - before, 0);
  // The wrapper really counts Eigen's mallocs inside the library: new Parameters allocate.
  const long probe = g_allocations.load();
  const Parameters fresh(critic.parameters().layout());
  EXPECT_GT(g_allocations.load() - probe, 0);
  EXPECT_EQ(fresh.size(), critic.parameters().size());
}

TEST(AllocationTest, PpoUpdateDoesNotAllocate) {
  const int obs = 11, act = 3, batch = 64;
  GaussianPolicy pi({.obs_dim = obs, .act_dim = act}, 1);
  ValueFunction v({.obs_dim = obs, .hidden = {64, 64}, .activation = Activation::kTanh}, 2);
  Adam pi_opt(pi.parameters().layout(), {}), v_opt(v.parameters().layout(), {});
  std::mt19937_64 rng(3);
  const Matrix s = RandomMatrix(obs, batch, rng), a = RandomMatrix(act, batch, rng);
  const RowVector old_logp = RandomMatrix(1, batch, rng), adv = RandomMatrix(1, batch, rng);
  const RowVector ret = RandomMatrix(1, batch, rng);
  const RowVector d_entropy = RowVector::Constant(batch, -0.01f / batch);
  RowVector logp, entropy, d_logp, dv;
  auto update = [&] {
    pi.Forward(s);
    pi.LogProb(a, logp);
    pi.Entropy(entropy);
    PpoClipLoss(logp, old_logp, adv, 0.2f, d_logp);
    pi.parameters().ZeroGrad();
    pi.Backward(a, d_logp, d_entropy);
    MseLoss(v.Forward(s), ret, dv, 0.5f);
    v.parameters().ZeroGrad();
    v.Backward(dv);
    ClipGradNorm({&pi.parameters(), &v.parameters()}, 0.5f);
    pi_opt.Step(pi.parameters());
    v_opt.Step(v.parameters());
  };
  update();
  const long before = g_allocations.load();
  for (int i = 0; i < 3; ++i) update();
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace apprentice::nets
