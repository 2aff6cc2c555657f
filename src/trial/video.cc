#include "trial/video.h"

#include <filesystem>

#include "io/captured_stderr.h"
#include "sim/sim_backend.h"
#include "trial/run_trial.h"

namespace mearm::trial {

VideoObserver::VideoObserver(std::string path, std::string camera, double fps)
    : path_(std::move(path)), camera_(std::move(camera)), file_(path_), period_s_(fps > 0 ? 1.0 / fps : 0.0) {
  if (!(fps > 0 && fps <= 100)) throw TrialError("video fps " + std::to_string(fps) + " must be in (0, 100]");
}

VideoObserver::~VideoObserver() = default;

void VideoObserver::OnStart(const std::string&, sim::Twin& twin) {
  if (mj_name2id(twin.model(), mjOBJ_CAMERA, camera_.c_str()) < 0) {
    throw TrialError("video camera '" + camera_ + "': the scene has no such camera");
  }
  twin_ = &twin;
  renderer_ = std::make_unique<sim::OffscreenRenderer>(twin.model(), 640, 480);
  const std::filesystem::path folder = std::filesystem::path(path_).parent_path();
  std::error_code ec;
  if (!folder.empty()) std::filesystem::create_directories(folder, ec);
  writer_ = media::VideoWriter::Open(file_.temp_path(), "avc1", 1.0 / period_s_, cv::Size(640, 480));
  if (!writer_) {
    throw TrialError("video " + path_ + ": OpenCV cannot write an H.264 MP4 there (check the folder, the .mp4 "
                     "extension and that OpenCV has its FFmpeg backend)");
  }
}

void VideoObserver::Write(const sim::Twin& twin) {
  writer_->Write(renderer_->RenderBgr(twin.model(), twin.data(), camera_));
  ++frames_;
}

void VideoObserver::OnStep(const sim::Twin& twin) {
  if (twin.time_s() + 1e-9 < next_s_) return;
  next_s_ += period_s_;
  Write(twin);
}

void VideoObserver::OnLink(const LinkState& state) { states_.push_back(state); }

void VideoObserver::OnEnd(const TrialResult& result) {
  if (result.config.backend == Backend::kSerial && !states_.empty()) {
    // Frame k shows the last STATE at or before k / fps.
    std::size_t i = 0;
    for (double t = states_.front().time_s; t <= states_.back().time_s + 1e-9; t += period_s_) {
      while (i + 1 < states_.size() && states_[i + 1].time_s <= t + 1e-9) ++i;
      twin_->SetArmPose(sim::PoseFromServoDegrees(states_[i].applied_deg));
      Write(*twin_);
    }
  }
  writer_->Close();
  CheckWhole();
  file_.Commit();
}

// OpenCV's writer reports no failed write: the file is read back, and must
// hold every frame (a full disk leaves it empty, or without its index).
void VideoObserver::CheckWhole() const {
  if (frames_ == 0) return;
  const io::CapturedStderr library_lines;  // FFmpeg's complaints about a cut file go into the line below
  const std::unique_ptr<media::VideoReader> back = media::VideoReader::OpenFile(file_.temp_path());
  const double held = back ? back->Get(media::VideoProperty::kFrameCount) : 0.0;
  if (held + 0.5 < frames_) {
    throw io::WriteError("video " + path_ + ": the file written holds " + std::to_string(static_cast<long>(held)) +
                         " of its " + std::to_string(frames_) + " frames (a full disk?)" + library_lines.InParentheses());
  }
}

}  // namespace mearm::trial
