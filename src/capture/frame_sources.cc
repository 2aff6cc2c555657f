#include "capture/frame_sources.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <string_view>
#include <system_error>
#include <vector>

#include "io/atomic_file.h"
#include "io/captured_stderr.h"
#include "media/codecs.h"

namespace mearm::capture {

namespace fs = std::filesystem;

namespace {

std::string Size(const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); }

bool IsImagePath(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm"}) {
    if (ext == e) return true;
  }
  return false;
}

// Every frame the calibration's size, 8-bit BGR.
cv::Mat Checked(cv::Mat frame, const std::string& what, const CameraOptions& o) {
  if (frame.empty()) throw CameraError("camera " + what + ": an empty frame");
  if ((o.width_px > 0 && frame.cols != o.width_px) || (o.height_px > 0 && frame.rows != o.height_px)) {
    throw CameraError("camera " + what + ": frames are " + Size(frame) + ", the camera calibration is for " +
                      std::to_string(o.width_px) + "x" + std::to_string(o.height_px) +
                      ": calibrate at this size, or record at that one");
  }
  if (frame.type() != CV_8UC3) throw CameraError("camera " + what + ": not an 8-bit colour frame");
  return frame;
}

cv::Mat ReadImage(const std::string& path, const CameraOptions& o) {
  const io::CapturedStderr library_lines;  // libpng's and libjpeg's complaints go into our one line
  cv::Mat m = media::ReadColorImage(path);
  if (m.empty()) throw CameraError("camera " + path + ": not an image OpenCV can read" + library_lines.InParentheses());
  return Checked(m, path, o);
}

class StillImage : public ReplaySource {
 public:
  StillImage(std::string path, const CameraOptions& o) : path_(std::move(path)), frame_(ReadImage(path_, o)) {}
  std::string name() const override { return "image:" + path_; }
  cv::Mat Capture() override {
    if (++captures_ > 1) ++repeats_;
    return frame_.clone();
  }
  std::size_t recorded() const override { return 1; }
  int repeats_past_end() const override { return repeats_; }

 private:
  std::string path_;
  cv::Mat frame_;
  int captures_ = 0, repeats_ = 0;
};

class ImageFolder : public ReplaySource {
 public:
  ImageFolder(std::string dir, const CameraOptions& o) : dir_(std::move(dir)), options_(o) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
      if (e.is_regular_file() && IsImagePath(e.path())) files_.push_back(e.path().string());
    }
    if (ec) throw CameraError("camera " + dir_ + ": cannot list the folder (" + ec.message() + ")");
    if (files_.empty()) {
      throw CameraError("camera " + dir_ + ": no frames in the folder (png, jpg, bmp or tif; `mearm sort --record-frames` writes them)");
    }
    std::sort(files_.begin(), files_.end());
    last_ = ReadImage(files_[0], options_);  // a wrong size or a bad file named now, not at the first pick
  }
  std::string name() const override { return "frames:" + dir_; }
  cv::Mat Capture() override {
    if (next_ >= files_.size()) {
      ++repeats_;
      return last_.clone();
    }
    if (next_ > 0) last_ = ReadImage(files_[next_], options_);
    ++next_;
    return last_.clone();
  }
  std::size_t recorded() const override { return files_.size(); }
  int repeats_past_end() const override { return repeats_; }

 private:
  std::string dir_;
  CameraOptions options_;
  std::vector<std::string> files_;
  std::size_t next_ = 0;
  cv::Mat last_;
  int repeats_ = 0;
};

class VideoFile : public ReplaySource {
 public:
  VideoFile(std::string path, const CameraOptions& o) : path_(std::move(path)), options_(o) {
    const io::CapturedStderr library_lines;  // FFmpeg's complaints go into our one line
    video_ = media::VideoReader::OpenFile(path_);
    if (!video_) {
      throw CameraError("camera " + path_ + ": OpenCV cannot open it as a video" + library_lines.InParentheses() +
                        ": give a video file, an image, a folder of frames, or a camera index like 0");
    }
    cv::Mat first;
    if (!video_->Read(&first) || first.empty()) throw CameraError("camera " + path_ + ": the video has no frames");
    first_ = Checked(first, path_, options_);
  }
  std::string name() const override { return "video:" + path_; }
  cv::Mat Capture() override {
    cv::Mat frame;
    if (!first_.empty()) {
      last_ = first_;
      first_.release();
      ++frames_;
      return last_.clone();
    }
    if (!ended_ && video_->Read(&frame) && !frame.empty()) {
      last_ = Checked(frame, path_, options_);
      ++frames_;
      return last_.clone();
    }
    ended_ = true;
    if (last_.empty()) throw CameraError("camera " + path_ + ": the video has no frames");
    ++repeats_;
    return last_.clone();
  }
  std::size_t recorded() const override { return static_cast<std::size_t>(frames_); }
  int repeats_past_end() const override { return repeats_; }

 private:
  std::string path_;
  CameraOptions options_;
  std::unique_ptr<media::VideoReader> video_;
  cv::Mat first_, last_;
  bool ended_ = false;
  int frames_ = 0, repeats_ = 0;
};

class UsbCamera : public backend::FrameSource {
 public:
  UsbCamera(const std::string& device, const CameraOptions& o) : device_(device), options_(o) {
    std::error_code ec;
    if (!fs::exists(device_, ec)) {
      throw CameraError("camera " + device_ + ": no such device: is the camera plugged in? (ls /dev/video*)");
    }
    camera_ = media::VideoReader::OpenCamera(device_);
    if (!camera_) {
      throw CameraError("camera " + device_ + ": V4L2 cannot open it (busy in another program, or no permission: "
                        "add yourself to the video group)");
    }
    if (o.width_px > 0) camera_->Set(media::VideoProperty::kFrameWidth, o.width_px);
    if (o.height_px > 0) camera_->Set(media::VideoProperty::kFrameHeight, o.height_px);
    camera_->Set(media::VideoProperty::kBufferSize, 1);
    for (int i = 0; i < o.warmup_frames; ++i) camera_->Grab();
    Checked(Read(), device_, o);  // the size it really gives, checked now rather than at the first pick
  }
  std::string name() const override { return "v4l2:" + device_; }
  cv::Mat Capture() override {
    for (int i = 0; i < options_.flush_frames; ++i) camera_->Grab();
    return Checked(Read(), device_, options_);
  }

 private:
  cv::Mat Read() {
    cv::Mat frame;
    for (int attempt = 0; attempt < 3; ++attempt) {
      if (camera_->Read(&frame) && !frame.empty()) return frame;
    }
    throw CameraError("camera " + device_ + ": no frame in 3 tries: was it unplugged?");
  }
  std::string device_;
  CameraOptions options_;
  std::unique_ptr<media::VideoReader> camera_;
};

bool AllDigits(const std::string& s) {
  return !s.empty() && s.size() < 4 && std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

}  // namespace

bool IsLiveCamera(const std::string& spec) { return AllDigits(spec) || spec.rfind("/dev/video", 0) == 0; }

std::unique_ptr<backend::FrameSource> OpenCamera(const std::string& spec, const CameraOptions& options) {
  if (spec.empty()) throw CameraError("--camera: empty (a camera index like 0, a video, an image or a folder of frames)");
  if (AllDigits(spec)) return std::make_unique<UsbCamera>("/dev/video" + spec, options);
  if (IsLiveCamera(spec)) return std::make_unique<UsbCamera>(spec, options);
  std::error_code ec;
  const fs::file_status st = fs::status(spec, ec);
  if (ec || !fs::exists(st)) {
    throw CameraError("camera " + spec + ": no such file or folder (a camera index like 0, a video, an image, or a "
                      "folder of recorded frames)");
  }
  if (fs::is_directory(st)) return std::make_unique<ImageFolder>(spec, options);
  if (IsImagePath(spec)) return std::make_unique<StillImage>(spec, options);
  return std::make_unique<VideoFile>(spec, options);
}

RecordingSource::RecordingSource(backend::FrameSource* inner, std::string dir) : inner_(inner), dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec || !fs::is_directory(dir_)) throw CameraError("--record-frames " + dir_ + ": cannot make the folder");
  // An earlier recording's frames would be replayed after this one's.
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() == 14 && n.rfind("frame_", 0) == 0 && n.substr(10) == ".png") fs::remove(e.path(), ec);
  }
}

std::string RecordingSource::FramePath(int i) const {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%04d.png", i);
  return (fs::path(dir_) / name).string();
}

cv::Mat RecordingSource::Capture() {
  cv::Mat frame = inner_->Capture();
  const std::string path = FramePath(saved_);
  std::vector<uchar> png;
  if (!media::EncodeImage(".png", frame, &png)) throw CameraError("--record-frames: cannot encode " + path);
  // Whole or not at all, every write checked: a full disk is io::WriteError naming the frame.
  io::WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
  ++saved_;
  return frame;
}

}  // namespace mearm::capture
