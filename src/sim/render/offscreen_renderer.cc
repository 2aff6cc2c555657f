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

namespace {

// FNV-1a over what mjr_makeContext reads from a model (MuJoCo 2.2.2's
// render_context.c): the visual options, the extent (shadow clip, fog,
// infinite planes), the planes, meshes, height fields and textures, and the
// size. 0 for a model with skins (not compared: never kept).
class Signature {
 public:
  template <typename T>
  void Add(const T* data, long count) {
    if (count <= 0 || !data) return;
    const auto* bytes = reinterpret_cast<const unsigned char*>(data);
    for (long i = 0; i < count * static_cast<long>(sizeof(T)); ++i) hash_ = (hash_ ^ bytes[i]) * 1099511628211ull;
  }
  template <typename T>
  void Add(const T& value) { Add(&value, 1); }
  std::uint64_t value() const { return hash_ == 0 ? 1 : hash_; }

 private:
  std::uint64_t hash_ = 14695981039346656037ull;
};

std::uint64_t AssetSignature(const mjModel* m, int width, int height) {
  if (m->nskin > 0) return 0;
  Signature s;
  s.Add(width), s.Add(height), s.Add(m->vis), s.Add(m->stat.extent);
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] != mjGEOM_PLANE) continue;
    s.Add(g), s.Add(m->geom_size + 3 * g, 3);
    const int mat = m->geom_matid[g];
    s.Add(mat);
    if (mat >= 0) s.Add(m->mat_texrepeat + 2 * mat, 2);
  }
  s.Add(m->nmesh), s.Add(m->nmeshvert), s.Add(m->nmeshface), s.Add(m->nmeshtexvert), s.Add(m->nmeshgraph);
  s.Add(m->mesh_vertadr, m->nmesh), s.Add(m->mesh_vertnum, m->nmesh), s.Add(m->mesh_texcoordadr, m->nmesh);
  s.Add(m->mesh_faceadr, m->nmesh), s.Add(m->mesh_facenum, m->nmesh), s.Add(m->mesh_graphadr, m->nmesh);
  s.Add(m->mesh_vert, 3L * m->nmeshvert), s.Add(m->mesh_normal, 3L * m->nmeshvert);
  s.Add(m->mesh_texcoord, 2L * m->nmeshtexvert), s.Add(m->mesh_face, 3L * m->nmeshface), s.Add(m->mesh_graph, m->nmeshgraph);
  s.Add(m->nhfield), s.Add(m->hfield_size, 4L * m->nhfield), s.Add(m->hfield_nrow, m->nhfield);
  s.Add(m->hfield_ncol, m->nhfield), s.Add(m->hfield_adr, m->nhfield), s.Add(m->hfield_data, m->nhfielddata);
  s.Add(m->ntex), s.Add(m->tex_type, m->ntex), s.Add(m->tex_height, m->ntex), s.Add(m->tex_width, m->ntex);
  s.Add(m->tex_adr, m->ntex), s.Add(m->tex_rgb, m->ntexdata);
  return s.value();
}

}  // namespace

// The contexts of the last renderer this thread destroyed, and the assets
// they were made for.
struct OffscreenRenderer::Spare {
  std::unique_ptr<Gl> gl;
  mjrContext context{};
  std::uint64_t assets = 0;
  void Free() {
    if (!gl) return;
    gl->MakeCurrent();
    mjr_freeContext(&context);
    gl.reset();
    assets = 0;
  }
  ~Spare() { Free(); }
};

std::atomic<long> OffscreenRenderer::made_{0};

OffscreenRenderer::Spare& OffscreenRenderer::ThreadSpare() {
  thread_local Spare spare;
  return spare;
}

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width_px, int height_px)
    : width_(width_px), height_(height_px) {
  if (width_px <= 0 || height_px <= 0) throw RenderError("render size must be positive");
  if (model->vis.global.offwidth < width_px || model->vis.global.offheight < height_px) {
    throw RenderError("the model's offscreen buffer is " + std::to_string(model->vis.global.offwidth) + "x" +
                      std::to_string(model->vis.global.offheight) + ", smaller than " + std::to_string(width_px) +
                      "x" + std::to_string(height_px) + ": raise <visual><global offwidth offheight>");
  }
  assets_ = AssetSignature(model, width_px, height_px);
  mjv_defaultScene(&scene_);
  mjr_defaultContext(&context_);
  mjv_defaultOption(&option_);
  mjv_defaultCamera(&camera_);
  Spare& spare = ThreadSpare();
  if (assets_ != 0 && spare.gl && spare.assets == assets_) {  // made for these assets: take it
    gl_ = std::move(spare.gl);
    context_ = spare.context;
    spare.assets = 0;
    gl_->MakeCurrent();
    mjv_makeScene(model, &scene_, 2000);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    rgb_.resize(static_cast<std::size_t>(width_px) * height_px * 3);
    return;
  }
  gl_ = std::make_unique<Gl>(width_px, height_px);
  mjv_makeScene(model, &scene_, 2000);
  mjr_makeContext(model, &context_, mjFONTSCALE_100);
  ++made_;
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw RenderError("no offscreen GL: the offscreen framebuffer is not supported by this GL");
  }
  rgb_.resize(static_cast<std::size_t>(width_px) * height_px * 3);
}

OffscreenRenderer::~OffscreenRenderer() {
  mjv_freeScene(&scene_);
  if (assets_ == 0) {
    gl_->MakeCurrent();
    mjr_freeContext(&context_);
    return;
  }
  Spare& spare = ThreadSpare();  // kept for the next renderer of these assets
  spare.Free();
  spare.gl = std::move(gl_);
  spare.context = context_;
  spare.assets = assets_;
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
