#include "app/panel_views.h"

#include <GL/gl.h>

#include <chrono>
#include <cstring>

namespace mearm::app {

namespace {

constexpr double kCmToM = 0.01;

// The colour a detection or a bin is drawn in.
void ColorOf(const std::string& name, float rgba[4], float alpha) {
  rgba[0] = name == "red" ? 0.9f : 0.2f;
  rgba[1] = name == "green" ? 0.8f : 0.2f;
  rgba[2] = name == "blue" ? 0.9f : 0.2f;
  rgba[3] = alpha;
}

}  // namespace

TwinView::TwinView() {
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
}

TwinView::~TwinView() {
  if (model_) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
}

bool TwinView::Load(const std::vector<unsigned char>& mjb) {
  if (mjb.empty()) return why_ = "the trial sent no model", false;
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), "twin.mjb", static_cast<int>(mjb.size())) != 0) {
    return why_ = "the twin's model does not fit MuJoCo's memory file system", false;
  }
  const int slot = mj_findFileVFS(vfs.get(), "twin.mjb");
  std::memcpy(vfs->filedata[slot], mjb.data(), mjb.size());
  mjModel* m = mj_loadModel("twin.mjb", vfs.get());
  mj_deleteVFS(vfs.get());
  if (!m) return why_ = "MuJoCo cannot read the twin's model the trial sent (MJB of another MuJoCo?)", false;
  if (model_) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    mj_deleteData(data_);
    mj_deleteModel(model_);
  }
  model_ = m;
  data_ = mj_makeData(m);
  mjv_makeScene(m, &scene_, 4000);
  // Software GL is bound by the cylinders' triangles: 12 slices (MuJoCo's
  // default 28) nearly double the frame rate under llvmpipe.
  m->vis.quality.numslices = 12;
  m->vis.quality.numstacks = 6;
  mjr_makeContext(m, &context_, mjFONTSCALE_100);
  // Software GL (llvmpipe, Xvfb) spends most of a frame on shadow maps and
  // reflections: the panel shows the arm without them.
  scene_.flags[mjRND_SHADOW] = 0;
  scene_.flags[mjRND_REFLECTION] = 0;
  mjv_defaultFreeCamera(m, &camera_);
  camera_.lookat[0] = -0.05, camera_.lookat[1] = 0.3, camera_.lookat[2] = 0.12;
  camera_.distance = 1.0, camera_.azimuth = 200, camera_.elevation = -32;
  mj_forward(model_, data_);
  why_.clear();
  return true;
}

void TwinView::Pose(const panel::PanelState& state) {
  if (static_cast<int>(state.qpos.size()) == model_->nq) {
    std::memcpy(data_->qpos, state.qpos.data(), sizeof(double) * state.qpos.size());
  }
  data_->time = state.sim_s;
  mj_forward(model_, data_);
}

void TwinView::AddMarkers(const panel::PanelState& state) {
  auto add = [&](int type, const mjtNum size[3], const mjtNum pos[3], const float rgba[4]) -> mjvGeom* {
    if (scene_.ngeom >= scene_.maxgeom) return nullptr;
    mjvGeom* g = scene_.geoms + scene_.ngeom++;
    mjv_initGeom(g, type, size, pos, nullptr, rgba);
    g->category = mjCAT_DECOR;
    return g;
  };
  if (state.live) {  // the target, a yellow ball
    const mjtNum size[3] = {0.006, 0, 0};
    const mjtNum pos[3] = {state.live->target_cm[0] * kCmToM, state.live->target_cm[1] * kCmToM,
                           state.live->target_cm[2] * kCmToM};
    const float rgba[4] = {1.0f, 0.85f, 0.1f, 0.8f};
    add(mjGEOM_SPHERE, size, pos, rgba);
  }
  const float path_rgba[4] = {0.1f, 0.9f, 0.9f, 0.9f};
  for (std::size_t i = 1; i < state.path_s_cm.size(); ++i) {  // the path of s, a thin cyan line
    const mjtNum size[3] = {0.002, 0.002, 0.002}, zero[3] = {0, 0, 0};
    mjvGeom* g = add(mjGEOM_CAPSULE, size, zero, path_rgba);
    if (!g) break;
    const auto& a = state.path_s_cm[i - 1];
    const auto& b = state.path_s_cm[i];
    mjv_makeConnector(g, mjGEOM_CAPSULE, 0.0015, a[0] * kCmToM, a[1] * kCmToM, a[2] * kCmToM, b[0] * kCmToM,
                      b[1] * kCmToM, b[2] * kCmToM);
  }
  for (const panel::DetectionView& d : state.detections) {  // where the camera puts each object
    if (!d.xy_cm) continue;
    const mjtNum size[3] = {0.011, 0.011, 0.006};
    const mjtNum pos[3] = {(*d.xy_cm)[0] * kCmToM, (*d.xy_cm)[1] * kCmToM, 0.006};
    float rgba[4];
    ColorOf(d.color, rgba, 0.35f);
    add(mjGEOM_CYLINDER, size, pos, rgba);
  }
}

void TwinView::Draw(const panel::PanelState& state, int x, int y, int width, int height) {
  if (!model_) {  // MuJoCo's GL is loaded with its first context: plain GL until then
    glEnable(GL_SCISSOR_TEST);
    glScissor(x, y, width, height);
    glClearColor(0.12f, 0.12f, 0.14f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    glDisable(GL_SCISSOR_TEST);
    return;
  }
  const mjrRect off = {0, 0, context_.offWidth, context_.offHeight};
  const auto now = std::chrono::steady_clock::now();
  const bool changed = state.state_version != drawn_state_ || moved_ || state.routes.size() != drawn_routes_;
  if (changed && now - drawn_at_ >= min_period_) {  // the scene again, offscreen
    Pose(state);
    mjv_updateScene(model_, data_, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    AddMarkers(state);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    mjr_render(off, &scene_, &context_);
    drawn_state_ = state.state_version;
    drawn_routes_ = state.routes.size();
    drawn_at_ = now;
    moved_ = false;
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjr_blitBuffer(off, {x, y, width, height}, 1, 0, &context_);  // every frame, the last scene
  mjr_setBuffer(mjFB_WINDOW, &context_);
}

void TwinView::Mouse(double dx_px, double dy_px, int button, double wheel, int height_px) {
  if (!model_ || height_px <= 0) return;
  const double h = height_px;
  moved_ |= dx_px != 0 || dy_px != 0 || wheel != 0;
  if (button == 0 && (dx_px != 0 || dy_px != 0)) mjv_moveCamera(model_, mjMOUSE_ROTATE_V, dx_px / h, dy_px / h, &scene_, &camera_);
  if (button == 1 && (dx_px != 0 || dy_px != 0)) mjv_moveCamera(model_, mjMOUSE_MOVE_V, dx_px / h, dy_px / h, &scene_, &camera_);
  if (wheel != 0) mjv_moveCamera(model_, mjMOUSE_ZOOM, 0, -0.05 * wheel, &scene_, &camera_);
}

FrameTexture::~FrameTexture() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void FrameTexture::Update(const std::vector<unsigned char>& bgr, int w, int h, int version) {
  if (version == version_ || bgr.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3) return;
  if (!texture_) glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, w, h, 0, GL_BGR, GL_UNSIGNED_BYTE, bgr.data());
  version_ = version;
}

}  // namespace mearm::app
