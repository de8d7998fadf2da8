#include "cfgail/viz/renderer.h"

#include <mujoco/mujoco.h>

#include <cstring>

#include "cfgail/core/error.h"
#include "cfgail/env/mujoco_util.h"
#include "cfgail/viz/gl_context.h"

namespace cfgail::viz {
namespace {

constexpr int kMinSize = 16, kMaxSize = 4096;
constexpr int kMaxSceneGeoms = 2000;

// the camera of Gymnasium-Robotics' Fetch tasks (DEFAULT_CAMERA_CONFIG)
void SetDefaultView(mjvCamera& cam) {
  cam.type = mjCAMERA_FREE;
  cam.distance = 2.5;
  cam.azimuth = 132.0;
  cam.elevation = -14.0;
  cam.lookat[0] = 1.3;
  cam.lookat[1] = 0.75;
  cam.lookat[2] = 0.55;
}

// "default" and the model's camera names, comma-separated
std::string CameraNames(const mjModel* m) {
  std::string names = kDefaultCamera;
  for (int i = 0; i < m->ncam; ++i) names += std::string(", ") + mj_id2name(m, mjOBJ_CAMERA, i);
  return names;
}

void CheckSize(const char* what, int value) {
  if (value < kMinSize || value > kMaxSize || value % 2 != 0) {
    throw Error(std::string("frame ") + what + " " + std::to_string(value) +
                ": expected an even number of pixels from 16 to 4096");
  }
}

}  // namespace

struct Renderer::Impl {
  env::FetchEnv& env;
  int width, height;
  GlContext gl;         // before the MuJoCo render context, which needs it current
  env::ModelPtr model;  // the env's model with an offscreen buffer of the frame size
  int target_site = -1;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;

  Impl(env::FetchEnv& e, int w, int h) : env(e), width(w), height(h) {
    mjv_defaultScene(&scene);
    mjv_defaultCamera(&camera);
    mjv_defaultOption(&option);
    mjr_defaultContext(&context);
  }
  ~Impl() {
    // the render context's GL objects are this context's; where EGL refuses, freeing them would
    // fail as well, and a destructor cannot report it: they go with the context
    try {
      gl.MakeCurrent();
      mjr_freeContext(&context);
    } catch (const Error&) {
    }
    mjv_freeScene(&scene);
  }
};

Renderer::Renderer(env::FetchEnv& env, int width, int height, const std::string& camera) {
  CheckSize("width", width);
  CheckSize("height", height);
  env::InstallMujocoHandlers();
  // the camera first: a bad name fails before any GL work
  const mjModel* source = env.Model();
  int camera_id = -1;
  if (camera != kDefaultCamera) {
    camera_id = mj_name2id(source, mjOBJ_CAMERA, camera.c_str());
    if (camera_id < 0) {
      throw Error("--camera " + camera + ": not a camera of " + env.Name() + " (expected one of " +
                  CameraNames(source) + ")");
    }
  }
  impl_ = std::make_unique<Impl>(env, width, height);
  Impl& r = *impl_;
  // a model copy whose offscreen buffer fits the frame (the env's model stays as it is)
  r.model.reset(mj_copyModel(nullptr, source));
  r.model->vis.global.offwidth = width;
  r.model->vis.global.offheight = height;
  r.target_site = env::RequireId(r.model.get(), mjOBJ_SITE, "target0");
  if (camera_id < 0) {
    SetDefaultView(r.camera);
  } else {
    r.camera.type = mjCAMERA_FIXED;
    r.camera.fixedcamid = camera_id;
  }
  // scene and render context, drawing into the offscreen buffer
  mjv_makeScene(r.model.get(), &r.scene, kMaxSceneGeoms);
  mjr_makeContext(r.model.get(), &r.context, height > 240 ? mjFONTSCALE_150 : mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN || r.context.offWidth < width ||
      r.context.offHeight < height) {
    throw Error("offscreen rendering: MuJoCo could not make a " + std::to_string(width) + "x" +
                std::to_string(height) + " offscreen buffer");
  }
}

Renderer::~Renderer() = default;

const std::string& Renderer::Backend() const { return impl_->gl.Description(); }

Frame Renderer::Render(const Caption& caption) {
  Impl& r = *impl_;
  r.gl.MakeCurrent();  // another renderer's context may be current
  // the scene of the env's state, the target site moved to the goal (GR's _render_callback)
  mjv_updateScene(r.model.get(), r.env.Data(), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  const std::vector<double>& goal = r.env.Goal();
  for (int i = 0; i < r.scene.ngeom; ++i) {
    mjvGeom& g = r.scene.geoms[i];
    if (g.objtype == mjOBJ_SITE && g.objid == r.target_site) {
      for (int k = 0; k < 3; ++k) g.pos[k] = static_cast<float>(goal[k]);
    }
  }
  // draw, caption, read back
  const mjrRect viewport = {0, 0, r.width, r.height};
  mjr_render(viewport, &r.scene, &r.context);
  if (!caption.labels.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, caption.labels.c_str(),
                caption.values.c_str(), &r.context);
  }
  Frame frame{r.width, r.height, std::vector<uint8_t>(static_cast<size_t>(r.width) * r.height * 3)};
  std::vector<uint8_t> bottom_up(frame.rgb.size());
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &r.context);
  // OpenGL's rows run bottom to top; a Frame's top to bottom
  const size_t row = static_cast<size_t>(r.width) * 3;
  for (int y = 0; y < r.height; ++y) {
    std::memcpy(&frame.rgb[y * row], &bottom_up[(r.height - 1 - y) * row], row);
  }
  return frame;
}

}  // namespace cfgail::viz
