#pragma once
/// @file
/// Offscreen rendering of a twin's camera into OpenCV images. OSMesa by
/// default (no display needed); EGL with -DMEARM_GL=EGL. The only part of the
/// project that touches GL. Frames are rendered when asked for, never per
/// physics step. A renderer's GL and render contexts are kept for the next
/// renderer of the same thread whose model has the same rendering assets
/// (meshes, textures, height fields, planes, visual options, extent: a
/// campaign's trials, told apart by a 64-bit hash of those assets), so a
/// trial does not build them again (OSMesa's context and mjr_makeContext).

#include <atomic>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

namespace mearm::sim {

/// No usable GL platform, or a rendering request the model cannot serve.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OffscreenRenderer {
 public:
  /// A GL context and MuJoCo render context for `model` at width × height.
  /// Throws RenderError naming what to install or change (the model's
  /// <visual><global offwidth/offheight> must be at least as large).
  OffscreenRenderer(const mjModel* model, int width_px, int height_px);
  /// Render contexts made (mjr_makeContext) in this process so far: the
  /// others were kept ones.
  static long ContextsMade() { return made_.load(); }
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// The camera's view as an upright 8-bit BGR image (CV_8UC3).
  /// Throws RenderError for an unknown camera.
  cv::Mat RenderBgr(const mjModel* model, const mjData* data, const std::string& camera);

  /// Ground-truth segmentation (CV_32S): the body id seen at each pixel, −1
  /// where no geom is (the same camera and size, no lighting).
  cv::Mat RenderBodyIds(const mjModel* model, const mjData* data, const std::string& camera);

  int width() const { return width_; }
  int height() const { return height_; }
  /// "osmesa" or "egl".
  static const char* Backend();

 private:
  void Render(const mjModel* model, const mjData* data, const std::string& camera, bool segment);
  struct Gl;
  struct Spare;
  static Spare& ThreadSpare();
  static std::atomic<long> made_;
  std::unique_ptr<Gl> gl_;
  std::uint64_t assets_ = 0;  // AssetSignature of the model; 0: never kept
  int width_, height_;
  mjvScene scene_;
  mjrContext context_;
  mjvOption option_;
  mjvCamera camera_;
  std::vector<unsigned char> rgb_;
};

}  // namespace mearm::sim
