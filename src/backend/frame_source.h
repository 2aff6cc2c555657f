#pragma once
/// @file
/// Where the controller's camera frames come from: the twin's rendered
/// overhead camera, a USB camera, or recorded frames.

#include <string>

#include <opencv2/core.hpp>

namespace mearm::backend {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::string name() const = 0;
  /// One upright BGR frame (CV_8UC3). Throws BackendError when none comes.
  virtual cv::Mat Capture() = 0;
};

}  // namespace mearm::backend
