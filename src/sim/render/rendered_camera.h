#pragma once
/// @file
/// The twin's overhead camera as a frame source: renders when read.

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
    return renderer_.RenderBgr(twin_->model(), twin_->data(), camera_);
  }
  OffscreenRenderer& renderer() { return renderer_; }

 private:
  Twin* twin_;
  std::string camera_;
  OffscreenRenderer renderer_;
};

}  // namespace mearm::sim
