// Owning pointers for MuJoCo objects, model loading (embedded default or a user's file) and the
// by-name lookups every task uses, so a task works on any model that has its named elements.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/common/config.h"

namespace apprentice::envs {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using UniqueMjModel = std::unique_ptr<mjModel, MjModelDeleter>;
using UniqueMjData = std::unique_ptr<mjData, MjDataDeleter>;
// One read-only model shared by every environment of a task (and every BatchedEnv slot).
using SharedMjModel = std::shared_ptr<const mjModel>;

// A loaded model and where it came from (used in error messages).
struct LoadedModel {
  SharedMjModel model;
  std::string label;  // "embedded:hopper.xml" or the file path
};

// Loads config "model_path" when present, else the embedded core/envs/models/<name>.xml.
// Throws Error(kModel) with MuJoCo's message when the XML does not compile.
LoadedModel LoadTaskModel(std::string_view name, const Config& config);
LoadedModel LoadModelFromFile(const std::string& path);
LoadedModel LoadModelFromString(std::string_view xml, std::string label);

// Addresses of one joint's coordinates. Invariant: nq/nv match the joint type (free 7/6,
// ball 4/3, slide and hinge 1/1).
struct JointRef {
  int id = -1;
  int qpos = -1;  // first index into qpos
  int dof = -1;   // first index into qvel
  int nq = 0;
  int nv = 0;
};

// By-name lookups that throw Error(kModel) "<task>: model <label> has no <kind> '<name>'".
class ModelLookup {
 public:
  ModelLookup(const mjModel* model, std::string task, std::string label)
      : model_(model), task_(std::move(task)), label_(std::move(label)) {}
  JointRef Joint(std::string_view name) const;
  int Body(std::string_view name) const;
  int Site(std::string_view name) const;
  int Geom(std::string_view name) const;
  // Throws unless the model has exactly n actuators.
  void RequireActuators(int n) const;
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  int Id(mjtObj type, std::string_view kind, std::string_view name) const;
  const mjModel* model_;
  std::string task_;
  std::string label_;
};

}  // namespace apprentice::envs
