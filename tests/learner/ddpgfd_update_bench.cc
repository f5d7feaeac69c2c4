// Benchmark of the DDPGfD learner's update (learner/ddpgfd/agent.h) on the arm insertion shapes
// of configs/insertion-ddpgfd.yaml: obs 26, act 7, 128-128 actor and twin critics, batch 256,
// 10-step sequences, a tenth of every batch demonstrations with BC, target smoothing, policy
// delay 2, observation normalisation. Times the update with the twin critics' shares on two
// threads (learner.parallel_critics) and one after the other (the default), in alternating
// repeats; prints "key=value" lines. The speed-up needs a second core that is free.
//   ddpgfd_update_bench [--seconds S] [--repeats R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/runtime/float_environment.h"
#include "learner/ddpgfd/agent.h"
#include "tests/learner/test_util.h"

namespace apprentice::learner::ddpgfd {
namespace {

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int Run(int argc, char** argv) {
  double seconds = 2.0;
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::puts("usage: ddpgfd_update_bench [--seconds S] [--repeats R]");
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "ddpgfd_update_bench: %s needs a value\n", a.c_str());
      return 2;
    }
    if (a == "--seconds") {
      seconds = std::atof(argv[++i]);
    } else if (a == "--repeats") {
      repeats = std::atoi(argv[++i]);
    } else {
      std::fprintf(stderr, "ddpgfd_update_bench: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  runtime::FlushDenormals();  // as every apprentice process
  const uint32_t B = 256, L = 11, od = 26, ad = 7;
  DdpgfdSettings s;
  s.batch_size = B;
  s.n_step = L - 1;
  s.critic_hidden = {128, 128};
  s.td3.twin_critics = true;
  s.td3.target_noise = 0.2f;
  s.td3.policy_delay = 2;
  s.bc_weight = 10.0f;
  s.q_filter = false;
  policy::PolicyConfig p = testing::SmallPolicy(od, ad, {128, 128});
  p.deterministic.action_low.assign(ad, -1.0f);
  p.deterministic.action_high.assign(ad, 1.0f);
  p.normalise_observations = true;
  std::vector<replay::SampleBatch> batches;
  for (uint64_t i = 0; i < 8; ++i) {
    batches.push_back(testing::RandomBatch(B, L, od, ad, 1 + i));
    for (uint32_t b = 0; b < B; ++b) batches.back().is_demo[b] = b % 10 == 0 ? 1 : 0;
  }
  std::vector<double> rate[2];
  for (int r = 0; r < repeats; ++r) {
    for (int parallel = 1; parallel >= 0; --parallel) {
      DdpgfdSettings m = s;
      m.parallel_critics = parallel == 1;
      DdpgfdAgent agent(m, p, 7);
      for (int w = 0; w < 20; ++w) agent.Update(batches[w % batches.size()], UpdateMode::kTrain);
      const auto start = std::chrono::steady_clock::now();
      uint64_t n = 0;
      double elapsed = 0;
      while (elapsed < seconds) {
        agent.Update(batches[n % batches.size()], UpdateMode::kTrain);
        ++n;
        elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      }
      rate[parallel].push_back(static_cast<double>(n) / elapsed);
    }
  }
  const double par = Median(rate[1]), seq = Median(rate[0]);
  std::printf("updates_per_s_parallel_critics=%.1f\n", par);
  std::printf("updates_per_s_sequential_critics=%.1f\n", seq);
  std::printf("parallel_vs_sequential=%.2f\n", seq > 0 ? par / seq : 0.0);
  return 0;
}

}  // namespace
}  // namespace apprentice::learner::ddpgfd

int main(int argc, char** argv) { return apprentice::learner::ddpgfd::Run(argc, argv); }
