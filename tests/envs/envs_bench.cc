// envs_bench: env steps per second on one core with uniform random actions, beside the raw
// mj_step rate of the same model and frame_skip, measured in the same run (interleaved rounds,
// best of each). Both replay one recorded workload (actions and episode starts), so they
// simulate identical states and the ratio is the env layer's overhead alone. Last line: RESULT envs
// <task>_ratio_vs_raw=... for hopper, halfcheetah, walker2d and humanoid. Usage: envs_bench
// [seconds_per_measurement (default 0.5)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/envs/mujoco_env.h"
#include "core/envs/random.h"
#include "core/envs/registry.h"

namespace apprentice::envs {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// A fixed workload: random actions and the episode boundaries an actor would meet, so the env
// and raw mj_step replay exactly the same physics.
struct Workload {
  std::vector<float> actions;                   // steps × act_dim
  std::vector<long> reset_after;                // step indices after which the episode ended
  std::vector<std::vector<double>> qpos, qvel;  // initial state of episode 1, 2, ...
  long steps = 0;
};

Workload Record(Env& env, const MujocoEnv& mujoco, double budget) {
  const EnvSpec& spec = env.spec();
  Workload w;
  std::vector<float> obs(spec.obs_dim);
  std::vector<float> action(spec.act_dim);
  Rng rng(1);
  uint64_t episode = 0;
  env.Reset(episode, obs);
  const auto start = Clock::now();
  while (Seconds(start) < budget) {
    for (int i = 0; i < spec.act_dim; ++i) {
      action[i] = static_cast<float>(rng.Uniform(spec.act_low[i], spec.act_high[i]));
    }
    w.actions.insert(w.actions.end(), action.begin(), action.end());
    const StepResult r = env.Step(action, obs);
    ++w.steps;
    if (r.terminated || r.truncated) {
      env.Reset(++episode, obs);
      w.reset_after.push_back(w.steps - 1);
      const mjData* d = mujoco.data();
      w.qpos.emplace_back(d->qpos, d->qpos + mujoco.model()->nq);
      w.qvel.emplace_back(d->qvel, d->qvel + mujoco.model()->nv);
    }
  }
  return w;
}

// Steps per second of the Env on the workload (auto-resetting like an actor does).
double EnvRate(Env& env, const Workload& w) {
  const size_t act_dim = env.spec().act_dim;
  std::vector<float> obs(env.spec().obs_dim);
  uint64_t episode = 0;
  size_t next_reset = 0;
  env.Reset(episode, obs);
  const auto start = Clock::now();
  for (long t = 0; t < w.steps; ++t) {
    env.Step(std::span<const float>(w.actions).subspan(t * act_dim, act_dim), obs);
    if (next_reset < w.reset_after.size() && w.reset_after[next_reset] == t) {
      env.Reset(++episode, obs);
      ++next_reset;
    }
  }
  return w.steps / Seconds(start);
}

// The same model, frame_skip, actions and episode starts with mj_step alone.
double RawRate(const MujocoEnv& env, const Workload& w) {
  const mjModel* m = env.model();
  UniqueMjData d(mj_makeData(m));
  const int act_dim = env.spec().act_dim;
  const int frame_skip = env.frame_skip();
  size_t next_reset = 0;
  mj_copyData(d.get(), m, env.data());  // not timed; only the starting point matters
  const auto start = Clock::now();
  for (long t = 0; t < w.steps; ++t) {
    const float* a = w.actions.data() + t * act_dim;
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = a[i];
    for (int f = 0; f < frame_skip; ++f) mj_step(m, d.get());
    if (next_reset < w.reset_after.size() && w.reset_after[next_reset] == t) {
      mj_resetData(m, d.get());
      std::copy(w.qpos[next_reset].begin(), w.qpos[next_reset].end(), d->qpos);
      std::copy(w.qvel[next_reset].begin(), w.qvel[next_reset].end(), d->qvel);
      ++next_reset;
    }
  }
  return w.steps / Seconds(start);
}

constexpr char kUsage[] =
    "usage: envs_bench [SECONDS]\n"
    "  env steps/s beside raw mj_step steps/s on one core, SECONDS per measurement (default 0.5)\n";

int Main(int argc, char** argv) {
  double budget = 0.5;
  if (argc > 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  if (argc == 2) {
    const std::string arg = argv[1];
    if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    char* end = nullptr;
    budget = std::strtod(argv[1], &end);
    if (end == argv[1] || *end != '\0' || !(budget > 0.0)) {
      std::fprintf(stderr, "envs_bench: SECONDS must be a positive number, got '%s'\n%s", argv[1],
                   kUsage);
      return 2;
    }
  }
  const char* tasks[] = {"hopper", "halfcheetah", "walker2d", "humanoid"};
  std::string result = "RESULT envs";
  for (const char* task : tasks) {
    auto env = MakeEnv(task);
    const auto& mujoco = dynamic_cast<const MujocoEnv&>(*env);
    auto replay = MakeEnv(task);
    const Workload w = Record(*replay, dynamic_cast<const MujocoEnv&>(*replay), budget);
    // The raw loop starts where the env's episode 0 starts.
    std::vector<float> obs(env->spec().obs_dim);
    double env_best = 0.0;
    double raw_best = 0.0;
    for (int round = 0; round < 3; ++round) {
      env->Reset(0, obs);
      raw_best = std::max(raw_best, RawRate(mujoco, w));
      env_best = std::max(env_best, EnvRate(*env, w));
    }
    const double ratio = env_best / raw_best;
    std::printf("%-12s env %9.0f steps/s   raw mj_step x%d %9.0f steps/s   ratio %.3f\n", task,
                env_best, mujoco.frame_skip(), raw_best, ratio);
    char field[96];
    std::snprintf(field, sizeof(field), " %s_ratio_vs_raw=%.3f", task, ratio);
    result += field;
  }
  std::printf("%s\n", result.c_str());
  return 0;
}

}  // namespace
}  // namespace apprentice::envs

int main(int argc, char** argv) { return apprentice::envs::Main(argc, argv); }
