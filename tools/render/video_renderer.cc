#include "tools/render/video_renderer.h"

#include <GL/osmesa.h>

#include <algorithm>
#include <cstring>

#include "core/common/error.h"
#include "core/envs/sparse_reward.h"

namespace apprentice::render {

struct OffscreenRenderer::Impl {
  OSMesaContext gl = nullptr;
  std::vector<unsigned char> gl_buffer;  // OSMesa's colour buffer (RGBA)
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  int width = 0, height = 0;
  std::vector<unsigned char> rgb, bgr;
};

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width, int height) : impl_(new Impl) {
  Impl& r = *impl_;
  r.width = width;
  r.height = height;
  r.gl = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (r.gl == nullptr) throw Error(ErrorCode::kInternal, "cannot create an OSMesa context");
  // MuJoCo's offscreen buffer is sized by the model's <visual><global offwidth/offheight>;
  // the OSMesa buffer is the default framebuffer and is what mjr_setBuffer(mjFB_WINDOW) uses.
  r.gl_buffer.resize(size_t(width) * height * 4);
  if (!OSMesaMakeCurrent(r.gl, r.gl_buffer.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(r.gl);
    throw Error(ErrorCode::kInternal, "cannot make the OSMesa context current");
  }
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  mjv_makeScene(model, &r.scene, 2000);
  mjr_makeContext(model, &r.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_WINDOW, &r.context);
  r.rgb.resize(size_t(width) * height * 3);
  r.bgr.resize(r.rgb.size());
}

OffscreenRenderer::~OffscreenRenderer() {
  Impl& r = *impl_;
  mjr_freeContext(&r.context);
  mjv_freeScene(&r.scene);
  OSMesaDestroyContext(r.gl);
}

const std::vector<unsigned char>& OffscreenRenderer::Render(const mjModel* model, mjData* data, int camera,
                                                            float distance) {
  Impl& r = *impl_;
  if (camera >= 0 && camera < model->ncam) {
    r.camera.type = mjCAMERA_FIXED;
    r.camera.fixedcamid = camera;
  } else {
    // Follow the first body below the world (the torso of locomotion tasks).
    r.camera.type = mjCAMERA_TRACKING;
    r.camera.trackbodyid = model->nbody > 1 ? 1 : 0;
    r.camera.distance = distance > 0 ? distance : std::min(3.5, 1.5 * model->stat.extent);
    r.camera.elevation = -15;
    r.camera.azimuth = 90;
  }
  mjrRect viewport = {0, 0, r.width, r.height};
  mjv_updateScene(model, data, &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  mjr_render(viewport, &r.scene, &r.context);
  mjr_readPixels(r.rgb.data(), nullptr, viewport, &r.context);
  // OpenGL's rows start at the bottom and are RGB; OpenCV wants the top row first, BGR.
  for (int y = 0; y < r.height; ++y) {
    const unsigned char* src = r.rgb.data() + size_t(r.height - 1 - y) * r.width * 3;
    unsigned char* dst = r.bgr.data() + size_t(y) * r.width * 3;
    for (int x = 0; x < r.width; ++x) {
      dst[3 * x] = src[3 * x + 2];
      dst[3 * x + 1] = src[3 * x + 1];
      dst[3 * x + 2] = src[3 * x];
    }
  }
  return r.bgr;
}

envs::MujocoEnv* FindMujocoEnv(envs::Env& env) {
  if (auto* m = dynamic_cast<envs::MujocoEnv*>(&env)) return m;
  if (auto* w = dynamic_cast<envs::SparseRewardEnv*>(&env)) return FindMujocoEnv(w->inner());
  return nullptr;
}

}  // namespace apprentice::render
