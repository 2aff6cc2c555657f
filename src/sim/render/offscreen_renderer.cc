#include "sim/render/offscreen_renderer.h"

#include <opencv2/imgproc.hpp>

#if defined(MEARM_GL_EGL)
#include <EGL/egl.h>
#else
#include <GL/osmesa.h>
#endif

namespace mearm::sim {

#if defined(MEARM_GL_EGL)
struct OffscreenRenderer::Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  Gl(int, int) {
    display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display == EGL_NO_DISPLAY || !eglInitialize(display, nullptr, nullptr)) {
      throw RenderError("no offscreen GL: EGL has no display (with Mesa and no GPU set EGL_PLATFORM=surfaceless; "
                        "else install a GPU driver with EGL, or build with the default -DMEARM_GL=OSMESA)");
    }
    // MuJoCo renders into its own framebuffer object: any pbuffer-capable
    // desktop-GL config will do.
    const EGLint attribs[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8,
                              EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(display, attribs, &config, 1, &n) || n < 1) {
      throw RenderError("no offscreen GL: EGL offers no desktop-GL config (install a GPU driver with EGL, "
                        "or build with the default -DMEARM_GL=OSMESA)");
    }
    eglBindAPI(EGL_OPENGL_API);
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT || !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      throw RenderError("no offscreen GL: EGL context creation failed");
    }
  }
  ~Gl() {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    eglTerminate(display);
  }
  void MakeCurrent() { eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context); }
};
const char* OffscreenRenderer::Backend() { return "egl"; }
#else
struct OffscreenRenderer::Gl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer;
  int w, h;
  Gl(int width, int height) : w(width), h(height) {
    context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
    if (!context) {
      throw RenderError("no offscreen GL: OSMesa context creation failed (install libosmesa6, "
                        "or build with -DMEARM_GL=EGL on a machine with a GPU)");
    }
    buffer.resize(static_cast<std::size_t>(w) * h * 4);
    MakeCurrent();
  }
  ~Gl() { OSMesaDestroyContext(context); }
  void MakeCurrent() {
    if (!OSMesaMakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, w, h)) {
      throw RenderError("no offscreen GL: OSMesaMakeCurrent failed");
    }
  }
};
const char* OffscreenRenderer::Backend() { return "osmesa"; }
#endif

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width_px, int height_px)
    : width_(width_px), height_(height_px) {
  if (width_px <= 0 || height_px <= 0) throw RenderError("render size must be positive");
  if (model->vis.global.offwidth < width_px || model->vis.global.offheight < height_px) {
    throw RenderError("the model's offscreen buffer is " + std::to_string(model->vis.global.offwidth) + "x" +
                      std::to_string(model->vis.global.offheight) + ", smaller than " + std::to_string(width_px) +
                      "x" + std::to_string(height_px) + ": raise <visual><global offwidth offheight>");
  }
  gl_ = std::make_unique<Gl>(width_px, height_px);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  mjv_makeScene(model, &scene_, 2000);
  mjr_makeContext(model, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw RenderError("no offscreen GL: the offscreen framebuffer is not supported by this GL");
  }
  rgb_.resize(static_cast<std::size_t>(width_px) * height_px * 3);
}

OffscreenRenderer::~OffscreenRenderer() {
  gl_->MakeCurrent();
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void OffscreenRenderer::Render(const mjModel* model, const mjData* data, const std::string& camera, bool segment) {
  const int cam = mj_name2id(model, mjOBJ_CAMERA, camera.c_str());
  if (cam < 0) throw RenderError("the scene has no camera '" + camera + "'");
  gl_->MakeCurrent();
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = cam;
  scene_.flags[mjRND_SEGMENT] = segment;
  scene_.flags[mjRND_IDCOLOR] = segment;
  mjv_updateScene(model, const_cast<mjData*>(data), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(rgb_.data(), nullptr, viewport, &context_);
}

cv::Mat OffscreenRenderer::RenderBgr(const mjModel* model, const mjData* data, const std::string& camera) {
  Render(model, data, camera, false);
  const cv::Mat rgb(height_, width_, CV_8UC3, rgb_.data());
  cv::Mat bgr;
  cv::flip(rgb, bgr, 0);  // GL rows run bottom-up
  cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat OffscreenRenderer::RenderBodyIds(const mjModel* model, const mjData* data, const std::string& camera) {
  Render(model, data, camera, true);
  cv::Mat ids(height_, width_, CV_32S);
  for (int y = 0; y < height_; ++y) {
    const unsigned char* row = &rgb_[static_cast<std::size_t>(height_ - 1 - y) * width_ * 3];
    int* out = ids.ptr<int>(y);
    for (int x = 0; x < width_; ++x) {
      // IDCOLOR encodes segid + 1 in the colour bytes, 0 for the background.
      const int seg = row[3 * x] | (row[3 * x + 1] << 8) | (row[3 * x + 2] << 16);
      int body = -1;
      if (seg > 0 && seg - 1 < scene_.ngeom) {
        const mjvGeom& g = scene_.geoms[seg - 1];
        if (g.objtype == mjOBJ_GEOM && g.objid >= 0) body = model->geom_bodyid[g.objid];
      }
      out[x] = body;
    }
  }
  return ids;
}

}  // namespace mearm::sim
