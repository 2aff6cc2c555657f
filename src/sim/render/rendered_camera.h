#pragma once
/// @file
/// The twin's overhead camera as a frame source: renders when read.

#include <cstdint>

#include <opencv2/core.hpp>

#include "backend/frame_source.h"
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
  OffscreenRenderer& renderer() { return renderer_; }

 private:
  Twin* twin_;
  std::string camera_;
  OffscreenRenderer renderer_;
  double noise_std_ = 0.0;
  cv::RNG rng_;
};

}  // namespace mearm::sim
