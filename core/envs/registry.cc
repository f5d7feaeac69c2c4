#include "core/envs/registry.h"

#include <cmath>
#include <string>
#include <utility>

#include "core/common/error.h"
#include "core/envs/ant.h"
#include "core/envs/cart_pole.h"
#include "core/envs/half_cheetah.h"
#include "core/envs/hopper.h"
#include "core/envs/humanoid.h"
#include "core/envs/insertion.h"
#include "core/envs/inverted_double_pendulum.h"
#include "core/envs/inverted_pendulum.h"
#include "core/envs/mountain_car.h"
#include "core/envs/pusher.h"
#include "core/envs/reacher.h"
#include "core/envs/sparse_reward.h"
#include "core/envs/swimmer.h"
#include "core/envs/walker2d.h"

namespace apprentice::envs {
namespace {

template <typename T>
std::unique_ptr<Env> Make(const Config& config) {
  return std::make_unique<T>(config);
}

double TorsoX(const Env& env) {
  return static_cast<const PlanarLocomotionEnv&>(env).forward_position();
}

// TYPE3 over a planar walker, k from sparse_k.
template <typename T>
std::unique_ptr<Env> Progress(const Config& config, double default_k, const char* name) {
  return std::make_unique<ProgressSparse>(
      std::make_unique<T>(config), TorsoX,
      config.Get<double>("sparse_k", default_k,
                         {"TYPE3: +1 each time the torso passes the next k-unit mark", 0}),
      name);
}

std::unique_ptr<Env> MountainCarSparse1(const Config& config) {
  // Distance to the goal region: 0 once position ≥ goal with velocity ≥ 0.
  Probe distance = [](const Env& env) {
    const auto& car = static_cast<const MountainCar&>(env);
    return car.at_goal() ? 0.0 : car.goal_position() - car.position();
  };
  return std::make_unique<GoalSparse>(
      std::make_unique<MountainCar>(config), distance,
      config.Get<double>("sparse_threshold", 0.0,
                         {"threshold of the sparse reward (TYPE1 distance, TYPE4 cos θ1)"}),
      config.Get<int>("sparse_steps", 1,
                      {"TYPE1/TYPE2: consecutive steps the condition must hold", 1}),
      "mountaincar-sparse1");
}

std::unique_ptr<Env> ReacherSparse1(const Config& config) {
  Probe distance = [](const Env& env) {
    return static_cast<const Reacher&>(env).fingertip_distance();
  };
  return std::make_unique<GoalSparse>(
      std::make_unique<Reacher>(config), distance,
      config.Get<double>("sparse_threshold", 0.01,
                         {"threshold of the sparse reward (TYPE1 distance, TYPE4 cos θ1)"}),
      config.Get<int>("sparse_steps", 5,
                      {"TYPE1/TYPE2: consecutive steps the condition must hold", 1}),
      "reacher-sparse1");
}

std::unique_ptr<Env> CartPoleSparse2(const Config& config) {
  Probe up = [](const Env& env) { return static_cast<const CartPole&>(env).pole_up() ? 1.0 : 0.0; };
  return std::make_unique<StayUpSparse>(
      std::make_unique<CartPole>(config), up,
      config.Get<int>("sparse_steps", 200,
                      {"TYPE1/TYPE2: consecutive steps the condition must hold", 1}),
      "cartpole-sparse2");
}

// TYPE2 on InvertedPendulum: +1 once the pole has stayed within ±0.2 rad (where the task would
// otherwise terminate) for sparse_steps consecutive steps; a random policy lasts ~10 steps.
std::unique_ptr<Env> InvertedPendulumSparse2(const Config& config) {
  Probe up = [](const Env& env) {
    return std::abs(static_cast<const InvertedPendulum&>(env).pole_angle()) <= 0.2 ? 1.0 : 0.0;
  };
  return std::make_unique<StayUpSparse>(
      std::make_unique<InvertedPendulum>(config), up,
      config.Get<int>("sparse_steps", 200,
                      {"TYPE1/TYPE2: consecutive steps the condition must hold", 1}),
      "inverted-pendulum-sparse2");
}

std::unique_ptr<Env> DoublePendulumSparse4(const Config& config) {
  Probe cos_theta1 = [](const Env& env) {
    return static_cast<const InvertedDoublePendulum&>(env).cos_first_angle();
  };
  return std::make_unique<ThresholdSparse>(
      std::make_unique<InvertedDoublePendulum>(config), cos_theta1,
      config.Get<double>("sparse_threshold", 0.89,
                         {"threshold of the sparse reward (TYPE1 distance, TYPE4 cos θ1)"}),
      "inverted-double-pendulum-sparse4");
}

std::unique_ptr<Env> HumanoidSparse3(const Config& config) {
  Probe x = [](const Env& env) { return static_cast<const Humanoid&>(env).torso_x(); };
  return std::make_unique<ProgressSparse>(
      std::make_unique<Humanoid>(config), x,
      config.Get<double>("sparse_k", 1.0,
                         {"TYPE3: +1 each time the torso passes the next k-unit mark", 0}),
      "humanoid-sparse3");
}

template <InsertionEnv::Kind kind, bool shaped,
          InsertionEnv::Variant variant = InsertionEnv::Variant::kStandard>
std::unique_ptr<Env> Insertion(const Config& config) {
  return std::make_unique<InsertionEnv>(kind, shaped, config, variant);
}

}  // namespace

std::span<const TaskEntry> Tasks() {
  static const TaskEntry kTasks[] = {
      {"hopper", "Gymnasium v5 Hopper, obs 11, act 3", Make<Hopper>},
      {"walker2d", "Gymnasium v5 Walker2d, obs 17, act 6", Make<Walker2d>},
      {"halfcheetah", "Gymnasium v5 HalfCheetah, obs 17, act 6", Make<HalfCheetah>},
      {"swimmer", "Gymnasium v5 Swimmer, obs 8, act 2", Make<Swimmer>},
      {"inverted-pendulum", "Gymnasium v5 InvertedPendulum, obs 4, act 1", Make<InvertedPendulum>},
      {"inverted-double-pendulum", "Gymnasium v5 InvertedDoublePendulum, obs 9, act 1",
       Make<InvertedDoublePendulum>},
      {"reacher", "Gymnasium v5 Reacher, obs 10, act 2", Make<Reacher>},
      {"ant", "Gymnasium v5 Ant, obs 105, act 8", Make<Ant>},
      {"humanoid", "Gymnasium v5 Humanoid, obs 348, act 17", Make<Humanoid>},
      {"humanoid-standup", "Gymnasium v5 HumanoidStandup, obs 348, act 17",
       [](const Config& c) -> std::unique_ptr<Env> { return std::make_unique<Humanoid>(c, true); }},
      {"pusher", "Gymnasium v5 Pusher, obs 23, act 7", Make<Pusher>},
      {"cartpole", "CartPole, 2 discrete actions binned from [-1, 1]", Make<CartPole>},
      {"cartpole-continuous", "CartPole, force = 10·a",
       [](const Config& c) -> std::unique_ptr<Env> { return std::make_unique<CartPole>(c, true); }},
      {"mountaincar", "MountainCar, 3 discrete actions binned from [-1, 1]", Make<MountainCar>},
      {"mountaincar-continuous", "MountainCarContinuous",
       [](const Config& c) -> std::unique_ptr<Env> {
         return std::make_unique<MountainCar>(c, true);
       }},
      {"hopper-sparse3", "TYPE3: +1 per k=1 of torso x (sparse_k)",
       [](const Config& c) { return Progress<Hopper>(c, 1.0, "hopper-sparse3"); }},
      {"walker2d-sparse3", "TYPE3: +1 per k=1 of torso x (sparse_k)",
       [](const Config& c) { return Progress<Walker2d>(c, 1.0, "walker2d-sparse3"); }},
      {"halfcheetah-sparse3", "TYPE3: +1 per k=15 of torso x (sparse_k)",
       [](const Config& c) { return Progress<HalfCheetah>(c, 15.0, "halfcheetah-sparse3"); }},
      {"humanoid-sparse3", "TYPE3: +1 per k=1 of torso x (sparse_k)", HumanoidSparse3},
      {"inverted-double-pendulum-sparse4", "TYPE4: +1 while cos θ1 > 0.89 (sparse_threshold)",
       DoublePendulumSparse4},
      {"cartpole-sparse2", "TYPE2: +1 once up for 200 steps (sparse_steps)", CartPoleSparse2},
      {"inverted-pendulum-sparse2", "TYPE2: +1 once the pole stayed up 200 steps (sparse_steps)",
       InvertedPendulumSparse2},
      {"mountaincar-sparse1", "TYPE1: +1 and done at the goal", MountainCarSparse1},
      {"reacher-sparse1",
       "TYPE1: +1 and done within 0.01 for 5 steps (sparse_threshold, "
       "sparse_steps)",
       ReacherSparse1},
      {"peg-insertion", "7-DoF arm peg-in-hole, +1 on insertion",
       Insertion<InsertionEnv::Kind::kPeg, false>},
      {"peg-insertion-shaped", "7-DoF arm peg-in-hole, shaped reward",
       Insertion<InsertionEnv::Kind::kPeg, true>},
      {"clip-insertion", "7-DoF arm clip insertion, +1 on insertion",
       Insertion<InsertionEnv::Kind::kClip, false>},
      {"clip-insertion-shaped", "7-DoF arm clip insertion, shaped reward",
       Insertion<InsertionEnv::Kind::kClip, true>},
      {"peg-insertion-hard", "peg-in-hole, wider start and hole randomisation, +1 on insertion",
       Insertion<InsertionEnv::Kind::kPeg, false, InsertionEnv::Variant::kHard>},
      {"peg-insertion-hard-shaped", "peg-in-hole, wider randomisation, shaped reward",
       Insertion<InsertionEnv::Kind::kPeg, true, InsertionEnv::Variant::kHard>},
      {"clip-insertion-hard", "clip insertion, wider start and slot randomisation, +1 on insertion",
       Insertion<InsertionEnv::Kind::kClip, false, InsertionEnv::Variant::kHard>},
      {"clip-insertion-hard-shaped", "clip insertion, wider randomisation, shaped reward",
       Insertion<InsertionEnv::Kind::kClip, true, InsertionEnv::Variant::kHard>},
  };
  return kTasks;
}

std::unique_ptr<Env> MakeEnv(std::string_view name, const Config& config) {
  for (const TaskEntry& task : Tasks()) {
    if (task.name == name) return task.make(config);
  }
  std::string known;
  for (const TaskEntry& task : Tasks())
    known += (known.empty() ? "" : ", ") + std::string(task.name);
  throw Error(ErrorCode::kConfig, config.source() + ": unknown task '" + std::string(name) +
                                      "'; known tasks: " + known);
}

}  // namespace apprentice::envs
