// Benchmark of apprentice::nets for scripts/bench/nets.sh, single-threaded:
//   sgemm  the machine's single-core sgemm peak (cblas_sgemm, 1024^3, column-major; best repeat)
//   ddpg   one DDPG update, batch 256, 256-256 actor and critic, Hopper sizes (obs 11, act 3):
//          critic step on the TD target of the target nets, actor step through grad_a Q,
//          Polyak updates of both targets; --ddpg-shape OBS,ACT,HIDDEN,BATCH times other shapes
//          (scripts/bench/ddpgfd.sh: the learner's own, e.g. 26,7,128,256 for the arm tasks)
//   ppo    one PPO minibatch update, batch 64, 64-64 tanh Gaussian policy and value net,
//          clipped surrogate + value loss, joint grad-norm clipping, Adam
//   act    an actor's per-step inference at batch 1: the DDPG policy (256-256) and the PPO
//          Gaussian policy (64-64), microseconds per call
//   denormal  the ddpg update with denormal weights planted (--denormal-fraction of the hidden
//          units of every net, 1/4 by default: their incoming and outgoing weights and biases,
//          so activations, deltas and weight gradients through them are denormal too), with
//          FTZ/DAZ off and on (core/runtime/float_environment.h), alternating repeats; every
//          update starts from the planted weights again (Adam would move them off denormal).
//          The other benchmarks run with the process's default float environment (FTZ/DAZ off).
// Prints "key=value" lines; rates are the median of --repeats timed runs of ~--seconds each.
#include <cblas.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "core/nets/critic.h"
#include "core/nets/deterministic_policy.h"
#include "core/nets/gaussian_policy.h"
#include "core/nets/losses.h"
#include "core/nets/optimiser.h"
#include "core/runtime/float_environment.h"

namespace apprentice::nets {
namespace {

using Clock = std::chrono::steady_clock;

Matrix Random(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<float> normal;
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

// Median (or, with best, the maximum) over repeats of calls per second, each repeat ~seconds.
double Rate(const std::function<void()>& fn, double seconds, int repeats, bool best = false) {
  for (int i = 0; i < 3; ++i) fn();
  int n = 1;
  double dt = 0;
  for (;;) {
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) fn();
    dt = std::chrono::duration<double>(Clock::now() - t0).count();
    if (dt > seconds / 4) break;
    n *= 2;
  }
  n = std::max(1, static_cast<int>(n * seconds / dt));
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) fn();
    rates.push_back(n / std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::sort(rates.begin(), rates.end());
  return best ? rates.back() : rates[rates.size() / 2];
}

// Sizes of the DDPG update (default: Hopper's, 256-256 nets, batch 256).
struct DdpgShape {
  int obs = 11, act = 3, hidden = 256, batch = 256;
};

struct Ddpg {
  const int kObs, kAct, kBatch;
  static constexpr float kGamma = 0.99f, kTau = 0.005f;
  DeterministicPolicy actor, actor_target;
  QCritic critic, critic_target;
  Adam actor_opt, critic_opt;
  Matrix s, a, s2;
  RowVector r, not_done, y, dq, dq_actor;

  explicit Ddpg(DdpgShape shape = {})
      : kObs(shape.obs),
        kAct(shape.act),
        kBatch(shape.batch),
        actor({.obs_dim = kObs, .act_dim = kAct, .hidden = {shape.hidden, shape.hidden}}, 1),
        actor_target(actor),
        critic({.obs_dim = kObs, .act_dim = kAct, .hidden = {shape.hidden, shape.hidden}}, 2),
        critic_target(critic),
        actor_opt(actor.parameters().layout(), {.learning_rate = 1e-4f}),
        critic_opt(critic.parameters().layout(), {.learning_rate = 1e-3f}) {
    std::mt19937_64 rng(3);
    s = Random(kObs, kBatch, rng);
    a = Random(kAct, kBatch, rng).array().tanh();
    s2 = Random(kObs, kBatch, rng);
    r = Random(1, kBatch, rng);
    not_done = RowVector::Ones(kBatch);
    dq_actor = RowVector::Constant(kBatch, -1.0f / kBatch);  // L_actor = -mean Q(s, pi(s))
  }

  void Update() {
    // TD target y = r + gamma * (1 - done) * Q'(s', pi'(s')).
    const Matrix& a2 = actor_target.Forward(s2);
    y = r + kGamma * not_done.cwiseProduct(critic_target.Forward(s2, a2));
    // Critic: mean (Q(s, a) - y)^2.
    MseLoss(critic.Forward(s, a), y, dq);
    critic.parameters().ZeroGrad();
    critic.Backward(dq, GradMode::kParams);
    critic_opt.Step(critic.parameters());
    // Actor: -mean Q(s, pi(s)), chained through grad_a Q (no critic weight gradients).
    const Matrix& pa = actor.Forward(s);
    critic.Forward(s, pa);
    const Matrix& da = critic.Backward(dq_actor, GradMode::kInputOnly);
    actor.parameters().ZeroGrad();
    actor.Backward(da);
    actor_opt.Step(actor.parameters());
    PolyakUpdate(actor.parameters(), actor_target.parameters(), kTau);
    PolyakUpdate(critic.parameters(), critic_target.parameters(), kTau);
  }

  // The GEMM flops Update executes (what gflops_fraction_of_sgemm counts).
  double Flops() const {
    const Mlp& pi = actor.mlp();
    const Mlp& q = critic.mlp();
    return pi.ForwardFlops(kBatch) + q.ForwardFlops(kBatch)                       // target
           + q.ForwardFlops(kBatch) + q.BackwardFlops(kBatch, GradMode::kParams)  // critic
           + pi.ForwardFlops(kBatch) + q.ForwardFlops(kBatch) +
           q.BackwardFlops(kBatch, GradMode::kInputOnly) +
           pi.BackwardFlops(kBatch, GradMode::kParams);  // actor
  }
};

struct Ppo {
  static constexpr int kObs = 11, kAct = 3, kBatch = 64;
  GaussianPolicy pi;
  ValueFunction v;
  Adam pi_opt, v_opt;
  Matrix s, a;
  RowVector old_logp, adv, ret, logp, entropy, d_logp, d_entropy, dv;

  Ppo()
      : pi({.obs_dim = kObs, .act_dim = kAct, .hidden = {64, 64}}, 4),
        v({.obs_dim = kObs, .hidden = {64, 64}, .activation = Activation::kTanh}, 5),
        pi_opt(pi.parameters().layout(), {.learning_rate = 3e-4f, .epsilon = 1e-5f}),
        v_opt(v.parameters().layout(), {.learning_rate = 3e-4f, .epsilon = 1e-5f}) {
    std::mt19937_64 rng(6);
    s = Random(kObs, kBatch, rng);
    a = Random(kAct, kBatch, rng);
    old_logp = Random(1, kBatch, rng).array() - 3.0f;
    adv = Random(1, kBatch, rng);
    ret = Random(1, kBatch, rng);
    d_entropy = RowVector::Zero(kBatch);  // entropy coefficient 0, as CleanRL's MuJoCo PPO
  }

  void Update() {
    pi.Forward(s);
    pi.LogProb(a, logp);
    pi.Entropy(entropy);
    PpoClipLoss(logp, old_logp, adv, 0.2f, d_logp);
    pi.parameters().ZeroGrad();
    pi.Backward(a, d_logp, d_entropy);
    MseLoss(v.Forward(s), ret, dv, 0.5f * 0.5f);  // vf_coef 0.5 times 0.5 (V - R)^2
    v.parameters().ZeroGrad();
    v.Backward(dv);
    ClipGradNorm({&pi.parameters(), &v.parameters()}, 0.5f);
    pi_opt.Step(pi.parameters());
    v_opt.Step(v.parameters());
  }
};

// Sets `fraction` of the hidden units of every layer of p (tensors "...l<i>.w", out x in, and
// "...l<i>.b") to denormal: their rows of l<i>.w and l<i>.b and their columns of l<i+1>.w get
// values of random sign and magnitude between 1e-41 and 1e-38. Returns the denormal count.
int64_t PlantDenormals(Parameters& p, double fraction, std::mt19937_64& rng) {
  static const std::regex kName(R"(.*l(\d+)\.(w|b))");
  std::vector<int> weights, biases;  // tensor index per layer
  const auto& tensors = p.layout().tensors();
  for (int t = 0; t < static_cast<int>(tensors.size()); ++t) {
    std::smatch m;
    if (!std::regex_match(tensors[t].name, m, kName)) continue;
    const size_t layer = std::stoul(m[1]);
    auto& list = m[2] == "w" ? weights : biases;
    if (list.size() <= layer) list.resize(layer + 1, -1);
    list[layer] = t;
  }
  std::uniform_real_distribution<float> log10_magnitude(-41.0f, -38.0f);
  std::bernoulli_distribution negative(0.5);
  auto denormal = [&] {
    const float v = std::pow(10.0f, log10_magnitude(rng));
    return negative(rng) ? -v : v;
  };
  const int every = std::max(1, static_cast<int>(1.0 / fraction + 0.5));
  for (size_t layer = 0; layer + 1 < weights.size(); ++layer) {  // hidden layers only
    MatrixMap w = p.tensor(weights[layer]), b = p.tensor(biases[layer]);
    MatrixMap next = p.tensor(weights[layer + 1]);
    for (Eigen::Index unit = 0; unit < w.rows(); unit += every) {
      for (Eigen::Index c = 0; c < w.cols(); ++c) w(unit, c) = denormal();
      b(unit, 0) = denormal();
      for (Eigen::Index r = 0; r < next.rows(); ++r) next(r, unit) = denormal();
    }
  }
  int64_t count = 0;
  for (float v : p.values()) count += std::fpclassify(v) == FP_SUBNORMAL;
  return count;
}

// The ddpg update from planted denormal weights: each call restores the planted values of the
// four nets (a copy of ~1 MB, the same cost in both float environments) and runs one update.
struct DenormalDdpg {
  Ddpg ddpg;
  Vector actor, actor_target, critic, critic_target;
  int64_t planted = 0, total = 0;

  explicit DenormalDdpg(double fraction) {
    std::mt19937_64 rng(11);
    planted += PlantDenormals(ddpg.actor.parameters(), fraction, rng);
    planted += PlantDenormals(ddpg.critic.parameters(), fraction, rng);
    planted *= 2;  // the targets are copies
    total = 2 * (ddpg.actor.parameters().size() + ddpg.critic.parameters().size());
    actor = actor_target = ddpg.actor.parameters().values();
    critic = critic_target = ddpg.critic.parameters().values();
  }
  void Update() {
    ddpg.actor.parameters().values() = actor;
    ddpg.actor_target.parameters().values() = actor_target;
    ddpg.critic.parameters().values() = critic;
    ddpg.critic_target.parameters().values() = critic_target;
    ddpg.Update();
  }
};

// Updates/s of DenormalDdpg with FTZ/DAZ off and on: both from the same call count, alternating
// within each repeat so that both see the same machine load; medians over repeats.
std::pair<double, double> DenormalRates(DenormalDdpg& d, double seconds, int repeats) {
  runtime::KeepDenormals();
  for (int i = 0; i < 3; ++i) d.Update();
  int n = 1;
  for (;;) {  // calibrated without flushing, the slower mode
    const auto t0 = Clock::now();
    for (int i = 0; i < n; ++i) d.Update();
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    if (dt > seconds / 4) {
      n = std::max(1, static_cast<int>(n * seconds / dt));
      break;
    }
    n *= 2;
  }
  std::vector<double> off, on;
  for (int r = 0; r < repeats; ++r) {
    for (const bool flush : {false, true}) {
      if (flush) {
        runtime::FlushDenormals();
      } else {
        runtime::KeepDenormals();
      }
      const auto t0 = Clock::now();
      for (int i = 0; i < n; ++i) d.Update();
      (flush ? on : off).push_back(n / std::chrono::duration<double>(Clock::now() - t0).count());
    }
  }
  runtime::KeepDenormals();
  std::sort(off.begin(), off.end());
  std::sort(on.begin(), on.end());
  return {off[off.size() / 2], on[on.size() / 2]};
}

double SgemmPeak(int n, double seconds, int repeats) {
  std::mt19937_64 rng(7);
  const Matrix a = Random(n, n, rng), b = Random(n, n, rng);
  Matrix c(n, n);
  const double rate = Rate(
      [&] {
        cblas_sgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0f, a.data(), n, b.data(),
                    n, 0.0f, c.data(), n);
      },
      seconds, repeats, /*best=*/true);  // a peak: other load on the core only lowers it
  return rate * 2.0 * n * n * n / 1e9;
}

}  // namespace
}  // namespace apprentice::nets

int main(int argc, char** argv) {
  using namespace apprentice::nets;
  double seconds = 1.0;
  double denormal_fraction = 0.25;
  int repeats = 5;
  DdpgShape ddpg_shape;
  std::vector<std::string> what;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (arg == "--repeats" && i + 1 < argc) {
      repeats = std::atoi(argv[++i]);
    } else if (arg == "--denormal-fraction" && i + 1 < argc) {
      denormal_fraction = std::atof(argv[++i]);
    } else if (arg == "--ddpg-shape" && i + 1 < argc) {
      DdpgShape& d = ddpg_shape;
      if (std::sscanf(argv[++i], "%d,%d,%d,%d", &d.obs, &d.act, &d.hidden, &d.batch) != 4 ||
          d.obs < 1 || d.act < 1 || d.hidden < 1 || d.batch < 1) {
        std::fprintf(stderr, "nets_bench: --ddpg-shape wants OBS,ACT,HIDDEN,BATCH (positive)\n");
        return 2;
      }
    } else if (arg == "sgemm" || arg == "ddpg" || arg == "ppo" || arg == "act" ||
               arg == "denormal") {
      what.push_back(arg);
    } else {
      std::fprintf(
          stderr,
          "usage: nets_bench [sgemm] [ddpg] [ppo] [act] [denormal] [--seconds S] [--repeats N]"
          " [--denormal-fraction F] [--ddpg-shape OBS,ACT,HIDDEN,BATCH]\n");
      return 2;
    }
  }
  if (what.empty()) what = {"sgemm", "ddpg", "ppo", "act", "denormal"};
  if (!(denormal_fraction > 0 && denormal_fraction <= 1)) {
    std::fprintf(stderr, "nets_bench: --denormal-fraction must be in (0, 1]\n");
    return 2;
  }
  Eigen::setNbThreads(1);
  const char* threads = std::getenv("OPENBLAS_NUM_THREADS");
  if (threads == nullptr || std::string(threads) != "1") {
    std::fprintf(stderr, "nets_bench: warning: OPENBLAS_NUM_THREADS is not 1\n");
  }
  for (const std::string& w : what) {
    if (w == "sgemm") {
      std::printf("sgemm_gflops=%.2f\n", SgemmPeak(1024, seconds, repeats));
    } else if (w == "ddpg") {
      Ddpg ddpg(ddpg_shape);
      const double rate = Rate([&] { ddpg.Update(); }, seconds, repeats);
      std::printf("ddpg_updates_per_s=%.1f\nddpg_mflop_per_update=%.2f\nddpg_gflops=%.2f\n", rate,
                  ddpg.Flops() / 1e6, rate * ddpg.Flops() / 1e9);
    } else if (w == "denormal") {
      DenormalDdpg d(denormal_fraction);
      const auto [off, on] = DenormalRates(d, seconds, repeats);
      std::printf(
          "ddpg_denormal_updates_per_s=%.1f\nddpg_denormal_ftz_updates_per_s=%.1f\n"
          "ddpg_denormal_weight_fraction=%.3f\n",
          off, on, static_cast<double>(d.planted) / d.total);
    } else if (w == "act") {
      DeterministicPolicy ddpg_pi({.obs_dim = 11, .act_dim = 3, .hidden = {256, 256}}, 8);
      GaussianPolicy ppo_pi({.obs_dim = 11, .act_dim = 3, .hidden = {64, 64}}, 9);
      const Matrix obs = Matrix::Random(11, 1);
      Matrix action;
      std::mt19937_64 rng(10);
      const double ddpg_rate = Rate([&] { ddpg_pi.Forward(obs); }, seconds / 2, repeats);
      const double ppo_rate = Rate(
          [&] {
            ppo_pi.Forward(obs);
            ppo_pi.Sample(rng, action);
          },
          seconds / 2, repeats);
      std::printf("act_ddpg_policy_us=%.2f\nact_ppo_policy_us=%.2f\n", 1e6 / ddpg_rate,
                  1e6 / ppo_rate);
    } else {
      Ppo ppo;
      std::printf("ppo_updates_per_s=%.1f\n", Rate([&] { ppo.Update(); }, seconds, repeats));
    }
    std::fflush(stdout);
  }
  return 0;
}
