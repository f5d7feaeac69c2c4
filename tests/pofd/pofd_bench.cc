// pofd_bench: POfD (PPO and TRPO) vs PPO vs GAIL on one sparse task, every method from the same
// ONE demonstration, in process (no DDS: the comparison is of algorithms, not of transport).
//   pofd_bench --task hopper-sparse3 --steps 300000 --expert-steps 300000 --out DIR
// 1. The demonstration: PPO trained on the DENSE task for --expert-steps, one greedy episode
//    recorded (an imperfect expert, as in POfD's table), unless --demos FILE is given.
// 2. Each method on the sparse task for --steps env steps; every --eval-every iterations the
//    greedy policy's dense return (mean of 5 episodes) goes to DIR/<task>.csv.
// 3. DIR/<task>.png: the curves. Last stdout line:
//    BENCH task=<task> demo=<return> pofd-ppo=<final> pofd-trpo=<final> ppo=<final> gail=<final>
//    steps=<n> (final = mean of the last three evaluations).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/demos/reader.h"
#include "core/demos/writer.h"
#include "core/envs/registry.h"
#include "core/nets/serialisation.h"
#include "core/plot/line_plot.h"
#include "core/policy/acting_policy.h"
#include "learner/pofd/iteration.h"

using namespace apprentice;
using namespace apprentice::learner::pofd;

namespace {

std::string DenseTask(const std::string& sparse) {
  if (sparse == "hopper-sparse3") return "hopper";
  if (sparse == "inverted-double-pendulum-sparse4") return "inverted-double-pendulum";
  if (sparse == "cartpole-sparse2") return "cartpole";
  if (sparse == "walker2d-sparse3") return "walker2d";
  if (sparse == "halfcheetah-sparse3") return "halfcheetah";
  throw apprentice::Error(apprentice::ErrorCode::kConfig,
                          "pofd_bench: no dense task known for " + sparse);
}

std::string Common(uint64_t seed, int batch) {
  return "run: {seed: " + std::to_string(seed) + "}\n" +
         "learner: {batch_steps: " + std::to_string(batch) +
         ", gamma: 0.99, gae_lambda: 0.97, discriminator: local, ppo: {epochs: 10, minibatch: "
         "64}}\n"
         "discriminator: {batch_size: 256, updates_per_round: 10, min_policy_steps: 1, "
         "window_steps: " +
         std::to_string(batch) + "}\n";
}

demos::DemoDataset MakeDemo(const std::string& dense, uint64_t expert_steps, int batch,
                            uint64_t seed, double* expert_return) {
  const Config config = Config::FromString(
      "task: {name: " + dense + "}\nalgorithm: ppo\n" + Common(seed, batch), "expert.yaml");
  LocalRunner expert(config, 8);
  while (expert.env_steps() < expert_steps) expert.Iterate();
  *expert_return = expert.Evaluate(3, 4242);
  // One greedy episode, recorded with its sparse reward for the sparse task.
  auto env = envs::MakeEnv(dense);
  const auto& spec = env->spec();
  demos::DemoDataset d;
  d.task = dense;
  d.source = "pofd_bench ppo expert " + std::to_string(expert_steps) + " steps";
  d.obs_dim = spec.obs_dim;
  d.act_dim = spec.act_dim;
  policy::ActingPolicy acting(expert.agent().policy_config(), 0);
  const auto w = nets::ExportWeights(expert.agent().policy().parameters());
  const auto state = expert.agent().normaliser().state();
  acting.Load(w.layout, w.layout_hash, w.values, expert.agent().normalises() ? &state : nullptr);
  std::mt19937_64 rng(1);
  std::vector<float> obs(spec.obs_dim), next(spec.obs_dim), act(spec.act_dim), none;
  env->Reset(999, obs);
  double ret = 0;
  for (;;) {
    acting.Act(obs, 1, true, rng, act, none);
    const auto r = env->Step(act, next);
    d.observations.insert(d.observations.end(), obs.begin(), obs.end());
    d.actions.insert(d.actions.end(), act.begin(), act.end());
    d.rewards.push_back(static_cast<float>(r.reward));
    d.dense_rewards.push_back(static_cast<float>(r.dense_reward));
    d.terminals.push_back(r.terminated);
    d.timeouts.push_back(!r.terminated && r.truncated);
    d.next_observations.insert(d.next_observations.end(), next.begin(), next.end());
    ret += r.dense_reward;
    obs = next;
    if (r.terminated || r.truncated) break;
  }
  d.episode_returns = {ret};
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pofd_bench: POfD vs PPO vs GAIL on a sparse task from one demonstration"};
  std::string task = "inverted-double-pendulum-sparse4", out = "bench-pofd", demos_path;
  uint64_t steps = 200000, expert_steps = 200000, seed = 1;
  int batch = 2048, eval_every = 5;
  std::vector<std::string> methods{"pofd-ppo", "pofd-trpo", "ppo", "gail"};
  app.add_option("--task", task, "sparse task");
  app.add_option("--steps", steps, "env steps per method");
  app.add_option("--expert-steps", expert_steps, "dense PPO steps for the demonstrator");
  app.add_option("--demos", demos_path,
                 "use this demonstration file instead of training a demonstrator");
  app.add_option("--batch", batch, "env steps per iteration");
  app.add_option("--eval-every", eval_every, "iterations between evaluations");
  app.add_option("--methods", methods, "algorithms to compare");
  app.add_option("--seed", seed, "run seed");
  app.add_option("--out", out, "output folder");
  std::vector<std::string> overrides;
  app.add_option("--set", overrides, "key=value overrides of the methods' configs");
  int envs_per_run = 8;
  app.add_option("--envs", envs_per_run, "environments stepped together");
  CLI11_PARSE(app, argc, argv);
  try {
    std::filesystem::create_directories(out);
    const std::string dense = DenseTask(task);
    const auto t0 = std::chrono::steady_clock::now();
    if (demos_path.empty()) {
      double expert_return = 0;
      const demos::DemoDataset d = MakeDemo(dense, expert_steps, batch, seed, &expert_return);
      demos_path = out + "/" + task + "-demo.h5";
      demos::WriteDataset(demos_path, d);
      std::printf(
          "%s: demonstrator = PPO on %s for %llu steps, greedy return %.1f; demonstration %zu "
          "steps, "
          "dense return %.1f (%.0f s)\n",
          task.c_str(), dense.c_str(), static_cast<unsigned long long>(expert_steps), expert_return,
          d.size(), d.episode_returns[0],
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    const double demo_return = demos::ReadDataset(demos_path).ComputeEpisodeReturns().at(0);
    std::ofstream csv(out + "/" + task + ".csv");
    csv << "task,method,iteration,env_steps,eval_dense_return,train_dense_return,wall_s\n";
    plot::Panel panel{
        task + " (one demonstration, return " + std::to_string(static_cast<int>(demo_return)) + ")",
        "env steps",
        "greedy dense return",
        {}};
    std::map<std::string, double> finals;
    for (const auto& method : methods) {
      Config config =
          Config::FromString("task: {name: " + task + "}\nalgorithm: " + method +
                                 "\ndemos: {path: " + demos_path + "}\n" + Common(seed, batch),
                             method + ".yaml");
      for (const auto& o : overrides) config.ApplyOverride(o);
      LocalRunner runner(config, envs_per_run);
      plot::Series series{method, {}, {}};
      std::vector<double> evals;
      const auto start = std::chrono::steady_clock::now();
      for (uint64_t it = 1; runner.env_steps() < steps; ++it) {
        const IterationLog log = runner.Iterate();
        if (it % eval_every == 0 || runner.env_steps() >= steps) {
          const double eval = runner.Evaluate(5, 4242 + it);
          const double wall =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          csv << task << "," << method << "," << it << "," << log.env_steps << "," << eval << ","
              << log.episodes.mean_dense() << "," << wall << "\n";
          csv.flush();
          series.x.push_back(static_cast<double>(log.env_steps));
          series.y.push_back(eval);
          evals.push_back(eval);
          std::printf(
              "  %s %s it %llu steps %llu eval %.1f train %.1f D %.2f/%.2f bonus %.3f (%.0f s)\n",
              task.c_str(), method.c_str(), static_cast<unsigned long long>(it),
              static_cast<unsigned long long>(log.env_steps), eval, log.episodes.mean_dense(),
              log.discriminator.expert_accuracy, log.discriminator.policy_accuracy, log.mean_bonus,
              wall);
          std::fflush(stdout);
        }
      }
      double final_sum = 0;
      const size_t k = std::min<size_t>(5, evals.size());
      for (size_t i = evals.size() - k; i < evals.size(); ++i) final_sum += evals[i];
      finals[method] = k ? final_sum / static_cast<double>(k) : 0.0;
      panel.series.push_back(series);
    }
    plot::WritePng(out + "/" + task + ".png", {panel}, 800, 500);
    std::printf("BENCH task=%s demo=%.1f", task.c_str(), demo_return);
    for (const auto& [m, v] : finals) std::printf(" %s=%.1f", m.c_str(), v);
    std::printf(" steps=%llu\n", static_cast<unsigned long long>(steps));
    return 0;
  } catch (const apprentice::Error& e) {
    std::fprintf(stderr, "pofd_bench: %s\n", e.what());
    return ExitCodeFor(e.code());
  }
}
