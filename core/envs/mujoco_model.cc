#include "core/envs/mujoco_model.h"

#include <cstring>
#include <fstream>
#include <utility>

#include "core/common/error.h"
#include "core/envs/embedded_models.h"

namespace apprentice::envs {
namespace {

SharedMjModel Share(mjModel* model) {
  return SharedMjModel(model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

// mj_loadXML reads only from files or a VFS; the VFS is large (~2 MB), so it lives on the heap.
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

}  // namespace

LoadedModel LoadModelFromString(std::string_view xml, std::string label) {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  constexpr char kName[] = "model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    throw Error(ErrorCode::kInternal, "cannot make a MuJoCo VFS file for " + label);
  }
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML(kName, vfs.get(), error, sizeof(error));
  if (model == nullptr) {
    throw Error(ErrorCode::kModel, "cannot load MuJoCo model " + label + ": " + error);
  }
  return {Share(model), std::move(label)};
}

LoadedModel LoadModelFromFile(const std::string& path) {
  if (!std::ifstream(path).good()) {
    throw Error(ErrorCode::kModel, "cannot read MuJoCo model file '" + path + "'");
  }
  char error[1024] = "";
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (model == nullptr) {
    throw Error(ErrorCode::kModel, "cannot load MuJoCo model '" + path + "': " + error);
  }
  return {Share(model), path};
}

LoadedModel LoadTaskModel(std::string_view name, const Config& config) {
  if (config.Has("model_path")) return LoadModelFromFile(config.Get<std::string>("model_path", KeyDoc{"MJCF model file instead of the task's own"}));
  for (const EmbeddedModel& embedded : EmbeddedModels()) {
    if (embedded.name == name) {
      return LoadModelFromString(embedded.xml, "embedded:" + std::string(name) + ".xml");
    }
  }
  throw Error(ErrorCode::kInternal, "no embedded model named '" + std::string(name) + "'");
}

void ModelLookup::Fail(const std::string& what) const {
  throw Error(ErrorCode::kModel, task_ + ": model " + label_ + " " + what);
}

int ModelLookup::Id(mjtObj type, std::string_view kind, std::string_view name) const {
  const std::string key(name);
  const int id = mj_name2id(model_, type, key.c_str());
  if (id < 0) Fail("has no " + std::string(kind) + " '" + key + "'");
  return id;
}

JointRef ModelLookup::Joint(std::string_view name) const {
  JointRef ref;
  ref.id = Id(mjOBJ_JOINT, "joint", name);
  ref.qpos = model_->jnt_qposadr[ref.id];
  ref.dof = model_->jnt_dofadr[ref.id];
  switch (model_->jnt_type[ref.id]) {
    case mjJNT_FREE:
      ref.nq = 7;
      ref.nv = 6;
      break;
    case mjJNT_BALL:
      ref.nq = 4;
      ref.nv = 3;
      break;
    default:
      ref.nq = 1;
      ref.nv = 1;
  }
  return ref;
}

int ModelLookup::Body(std::string_view name) const { return Id(mjOBJ_BODY, "body", name); }
int ModelLookup::Site(std::string_view name) const { return Id(mjOBJ_SITE, "site", name); }
int ModelLookup::Geom(std::string_view name) const { return Id(mjOBJ_GEOM, "geom", name); }

void ModelLookup::RequireActuators(int n) const {
  if (model_->nu != n) {
    Fail("has " + std::to_string(model_->nu) + " actuators; the task needs " + std::to_string(n));
  }
}

}  // namespace apprentice::envs
