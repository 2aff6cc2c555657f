#pragma once
/// @file
/// Image and video files, through OpenCV's imgcodecs and videoio. Those two
/// pull in about 220 shared libraries (FFmpeg, GStreamer, GDCM, …) that cost
/// a command a quarter of a second to load before main() (three times that
/// under AddressSanitizer), whether it touches an image or not. So they live
/// in a module, libmearm_media_codecs.so, loaded on the first call here:
/// a campaign, a trial without --video, a refusal start in a third of the
/// time. The module is looked for at $MEARM_MEDIA_MODULE, beside the
/// executable, then where the build wrote it.

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mearm::media {

/// The module is missing or broken: the message names it and what to do.
class MediaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An image encoded in the format of `extension` (".png", ".jpg"); false if
/// OpenCV cannot.
bool EncodeImage(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>* bytes);
/// An image file as 8-bit BGR; empty when it cannot be read.
cv::Mat ReadColorImage(const std::string& path);

enum class VideoProperty { kFrameWidth, kFrameHeight, kBufferSize, kFrameCount };

/// Frames from a video file (FFmpeg) or a V4L2 camera.
class VideoReader {
 public:
  virtual ~VideoReader() = default;
  /// A video file; null when FFmpeg cannot open it.
  static std::unique_ptr<VideoReader> OpenFile(const std::string& path);
  /// A camera device (/dev/videoN); null when V4L2 cannot open it.
  static std::unique_ptr<VideoReader> OpenCamera(const std::string& device);
  virtual bool Read(cv::Mat* frame) = 0;
  virtual bool Grab() = 0;
  virtual bool Set(VideoProperty property, double value) = 0;
  virtual double Get(VideoProperty property) const = 0;
};

/// A video file written frame by frame.
class VideoWriter {
 public:
  virtual ~VideoWriter() = default;
  /// `fourcc`: four characters ("avc1": H.264). Null when it cannot be opened.
  static std::unique_ptr<VideoWriter> Open(const std::string& path, const char (&fourcc)[5], double fps,
                                           cv::Size size);
  virtual void Write(const cv::Mat& frame) = 0;
  /// Finishes the file (the destructor does too).
  virtual void Close() = 0;
};

/// True when the module is loaded in this process (a test of the start-up).
bool CodecsLoaded();

}  // namespace mearm::media
