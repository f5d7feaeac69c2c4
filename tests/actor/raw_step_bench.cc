// Raw MuJoCo stepping rate of a task's model with its frame_skip and random controls, no policy
// and no DDS: the baseline of scripts/bench/actor.sh. Prints "env_steps_per_s=...".
#include <chrono>
#include <cstdio>
#include <random>

#include <CLI/CLI.hpp>
#include <mujoco/mujoco.h>

#include "core/common/config.h"
#include "core/envs/mujoco_model.h"

int main(int argc, char** argv) {
  CLI::App app{"raw mj_step rate of an embedded task model"};
  std::string model = "hopper";
  int frame_skip = 4;
  double seconds = 3;
  app.add_option("--model", model, "embedded model name (core/envs/models/<name>.xml)");
  app.add_option("--frame-skip", frame_skip, "mj_step calls per env step");
  app.add_option("--seconds", seconds, "how long to step");
  CLI11_PARSE(app, argc, argv);
  auto loaded = apprentice::envs::LoadTaskModel(model, apprentice::Config());
  const mjModel* m = loaded.model.get();
  apprentice::envs::UniqueMjData d(mj_makeData(m));
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  uint64_t steps = 0;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int k = 0; k < 1000; ++k) {
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = u(rng);
      for (int s = 0; s < frame_skip; ++s) mj_step(m, d.get());
      if (++steps % 200 == 0) mj_resetData(m, d.get());  // stay near the start state, as episodes do
    }
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  std::printf("env_steps_per_s=%.1f\n", steps / elapsed);
  return 0;
}
