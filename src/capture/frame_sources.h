#pragma once
/// @file
/// Frame sources for the real cell and for replays: a USB camera through
/// OpenCV's VideoCapture (V4L2), a video file, one image, or a folder of
/// recorded frames; and a recorder that saves whatever another source gives.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "backend/arm_backend.h"
#include "backend/frame_source.h"

namespace mearm::capture {

/// No camera, an unreadable file, frames of the wrong size.
class CameraError : public backend::BackendError {
 public:
  using backend::BackendError::BackendError;
};

struct CameraOptions {
  /// The size the camera calibration is for (0: any). A live camera is asked
  /// for it; any frame of another size is an error naming both.
  int width_px = 0, height_px = 0;
  /// Live camera: frames read and thrown away after opening (exposure settles).
  int warmup_frames = 10;
  /// Live camera: frames grabbed and dropped before each capture, so the one
  /// returned shows the table now, not what the driver buffered while the arm moved.
  int flush_frames = 4;
};

/// A source that replays frames knows how many it had and how often it
/// had to repeat its last one (the run asked for more than were recorded).
class ReplaySource : public backend::FrameSource {
 public:
  virtual std::size_t recorded() const = 0;
  virtual int repeats_past_end() const = 0;
};

/// Opens what `--camera` names:
///   "0", "1", … or "/dev/videoN"   a V4L2 camera;
///   a folder                        its images (png, jpg, bmp, tif) in name order, then the last one held;
///   an image file                   that image, every time;
///   any other file                  a video, frame by frame, then the last one held.
/// Throws CameraError naming `spec` and what to do.
std::unique_ptr<backend::FrameSource> OpenCamera(const std::string& spec, const CameraOptions& options = {});

/// True when `spec` names a live camera (an index or a /dev/video path).
bool IsLiveCamera(const std::string& spec);

/// Saves every frame `inner` gives as <dir>/frame_0000.png, frame_0001.png, …
/// (a folder `--camera` replays). Throws CameraError when it cannot write.
class RecordingSource : public backend::FrameSource {
 public:
  RecordingSource(backend::FrameSource* inner, std::string dir);
  std::string name() const override { return inner_->name(); }
  cv::Mat Capture() override;
  int saved() const { return saved_; }
  /// The path of frame i.
  std::string FramePath(int i) const;

 private:
  backend::FrameSource* inner_;
  std::string dir_;
  int saved_ = 0;
};

}  // namespace mearm::capture
