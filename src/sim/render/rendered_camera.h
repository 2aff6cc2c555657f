#pragma once
/// @file
/// The twin's overhead camera as a frame source: renders when read.

#include <array>
#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "backend/frame_source.h"
#include "core/units.h"
#include "sim/render/offscreen_renderer.h"
#include "sim/twin.h"

namespace mearm::sim {

class RenderedCamera : public backend::FrameSource {
 public:
  RenderedCamera(Twin* twin, std::string camera = "overhead", int width_px = 640, int height_px = 480)
      : twin_(twin), camera_(std::move(camera)), renderer_(twin->model(), width_px, height_px) {}
  std::string name() const override { return "twin:" + camera_; }
  cv::Mat Capture() override {
    mj_forward(twin_->model(), twin_->data());  // positions current for the renderer
    const Shaken shaken(this);
    cv::Mat frame = renderer_.RenderBgr(twin_->model(), twin_->data(), camera_);
    if (noise_std_ > 0.0) {
      cv::Mat noise(frame.size(), CV_32FC3);
      rng_.fill(noise, cv::RNG::NORMAL, 0.0, noise_std_);
      cv::Mat noisy;
      frame.convertTo(noisy, CV_32FC3);
      noisy += noise;
      noisy.convertTo(frame, CV_8UC3);  // rounds and saturates to 0..255
    }
    return frame;
  }
  /// Gaussian sensor noise on every pixel and channel of every frame
  /// (8-bit levels), from its own seeded stream: the same seed gives the
  /// same frames. 0 turns it off.
  void SetPixelNoise(double std_levels, std::uint64_t seed) {
    noise_std_ = std_levels;
    rng_ = cv::RNG(seed);
  }
  /// The mount's sway from one frame to the next: for each frame the true
  /// camera turns by N(0, std_deg[0]) about its own x axis and N(0,
  /// std_deg[1]) about its y axis (the picture shifts in v and u; the
  /// calibration the pipeline projects with stays), from its own seeded
  /// stream. Zeros turn it off and draw nothing.
  void SetShake(std::array<double, 2> std_deg, std::uint64_t seed) {
    shake_std_deg_ = std_deg;
    shake_rng_ = cv::RNG(seed);
    camera_id_ = mj_name2id(twin_->model(), mjOBJ_CAMERA, camera_.c_str());  // once, not every frame
  }
  OffscreenRenderer& renderer() { return renderer_; }

 private:
  // Turns the camera for one frame (mj_forward set its pose) and puts it back.
  class Shaken {
   public:
    explicit Shaken(RenderedCamera* c) : c_(c) {
      if (c->shake_std_deg_[0] <= 0.0 && c->shake_std_deg_[1] <= 0.0) return;
      if (c->camera_id_ < 0) return;  // the renderer names the missing camera
      cam_ = c->camera_id_;
      const double about_x = DegToRad(c->shake_rng_.gaussian(c->shake_std_deg_[0]));  // both drawn, so that one
      const double about_y = DegToRad(c->shake_rng_.gaussian(c->shake_std_deg_[1]));  // axis leaves the other's alone
      Eigen::Map<Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_WC(c->twin_->data()->cam_xmat + 9 * cam_);
      saved_ = R_WC;
      R_WC = saved_ * (Eigen::AngleAxisd(about_x, Eigen::Vector3d::UnitX()) *
                       Eigen::AngleAxisd(about_y, Eigen::Vector3d::UnitY())).toRotationMatrix();
    }
    ~Shaken() {
      if (cam_ < 0) return;
      Eigen::Map<Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(c_->twin_->data()->cam_xmat + 9 * cam_) = saved_;
    }
    Shaken(const Shaken&) = delete;
    Shaken& operator=(const Shaken&) = delete;

   private:
    RenderedCamera* c_;
    int cam_ = -1;
    Eigen::Matrix3d saved_;
  };

  Twin* twin_;
  std::string camera_;
  OffscreenRenderer renderer_;
  double noise_std_ = 0.0;
  cv::RNG rng_;
  std::array<double, 2> shake_std_deg_{};
  cv::RNG shake_rng_;
  int camera_id_ = -1;
};

}  // namespace mearm::sim
