#pragma once
/// @file
/// A trial as an MP4 (H.264, `avc1`: what browsers and reports play): a
/// scene camera rendered offscreen every 1/fps of the twin's simulated time
/// (sim, hil), or the twin mirroring the real arm, sampled from its STATEs
/// at the same rate after the trial (serial: rendering during the run would
/// hold up the link).

#include <memory>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "media/codecs.h"
#include "sim/render/offscreen_renderer.h"
#include "trial/observer.h"

namespace mearm::trial {

class VideoObserver : public TrialObserver {
 public:
  /// `fps` in (0, 100]. Throws TrialError for an fps out of range.
  VideoObserver(std::string path, std::string camera, double fps);
  ~VideoObserver() override;
  /// Opens the file (a temporary beside `path`, renamed over it when the
  /// video is whole, in OnEnd) and checks the camera: throws TrialError
  /// naming either.
  void OnStart(const std::string& scene, sim::Twin& twin) override;
  void OnStep(const sim::Twin& twin) override;
  void OnLink(const LinkState& state) override;
  void OnEnd(const TrialResult& result) override;

  const std::string& path() const { return path_; }
  int frames() const { return frames_; }

 private:
  void Write(const sim::Twin& twin);
  void CheckWhole() const;  // throws io::WriteError unless the file holds every frame
  std::string path_, camera_;
  io::TempBeside file_;
  double period_s_, next_s_ = 0.0;
  sim::Twin* twin_ = nullptr;
  std::unique_ptr<sim::OffscreenRenderer> renderer_;
  std::unique_ptr<media::VideoWriter> writer_;
  std::vector<LinkState> states_;  // serial: the mirror's poses, rendered at the end
  int frames_ = 0;
};

}  // namespace mearm::trial
