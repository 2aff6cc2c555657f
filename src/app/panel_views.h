#pragma once
/// @file
/// The panel window's GL pieces: the twin drawn by MuJoCo from the trial's
/// latest state, and the camera frame as a texture. GLX only (no OSMesa in
/// this process): see panel/trial_process.h.

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include "panel/panel_model.h"

namespace mearm::app {

/// The twin in 3D: the trial's compiled model, posed from each state
/// message (a consistent snapshot: one qpos the trial sent whole), with the
/// live route's target, the path of `s` and the detections drawn.
class TwinView {
 public:
  TwinView();
  ~TwinView();
  TwinView(const TwinView&) = delete;
  TwinView& operator=(const TwinView&) = delete;

  /// Loads a model the trial sent (MJB); false, with why(), when MuJoCo cannot.
  bool Load(const std::vector<unsigned char>& mjb);
  bool loaded() const { return model_ != nullptr; }
  const std::string& why() const { return why_; }
  /// Draws into the window's framebuffer (GL's origin: bottom left).
  void Draw(const panel::PanelState& state, int x, int y, int width, int height);
  /// Mouse in the pane: drag with the left button to orbit, the right to
  /// pan, the wheel to zoom (as MuJoCo's simulate does).
  void Mouse(double dx_px, double dy_px, int button, double wheel, int height_px);

 private:
  void Pose(const panel::PanelState& state);
  void AddMarkers(const panel::PanelState& state);
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  mjvScene scene_;
  mjrContext context_;
  mjvCamera camera_;
  mjvOption option_;
  std::string why_;
  // The scene is drawn offscreen when the state or the view changed, at most
  // every min_period_ (llvmpipe: about 20 ms a scene); blitted every frame.
  int drawn_state_ = -1;
  std::size_t drawn_routes_ = 0;
  bool moved_ = false;
  std::chrono::steady_clock::time_point drawn_at_{};
  std::chrono::steady_clock::duration min_period_ = std::chrono::milliseconds(33);
};

/// The latest camera frame as a GL texture, uploaded when a new one comes.
class FrameTexture {
 public:
  ~FrameTexture();
  /// Uploads `bgr` (w × h × 3) when `version` is new.
  void Update(const std::vector<unsigned char>& bgr, int w, int h, int version);
  unsigned int id() const { return texture_; }
  int version() const { return version_; }
  bool empty() const { return version_ == 0; }
  /// Shows nothing until the next Update.
  void Reset() { version_ = 0; }

 private:
  unsigned int texture_ = 0;
  int version_ = 0;
};

}  // namespace mearm::app
