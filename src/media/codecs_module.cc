// libmearm_media_codecs.so: OpenCV's imgcodecs and videoio behind the table
// of codecs_table.h (loaded by codecs.cc on first use).
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "media/codecs_table.h"

namespace mearm::media {
namespace {

int CvProperty(VideoProperty p) {
  switch (p) {
    case VideoProperty::kFrameWidth: return cv::CAP_PROP_FRAME_WIDTH;
    case VideoProperty::kFrameHeight: return cv::CAP_PROP_FRAME_HEIGHT;
    case VideoProperty::kBufferSize: return cv::CAP_PROP_BUFFERSIZE;
    case VideoProperty::kFrameCount: return cv::CAP_PROP_FRAME_COUNT;
  }
  return -1;
}

class CvReader : public VideoReader {
 public:
  bool Open(const std::string& what, int api) { return capture_.open(what, api) && capture_.isOpened(); }
  bool Read(cv::Mat* frame) override { return capture_.read(*frame); }
  bool Grab() override { return capture_.grab(); }
  bool Set(VideoProperty p, double value) override { return capture_.set(CvProperty(p), value); }
  double Get(VideoProperty p) const override { return capture_.get(CvProperty(p)); }

 private:
  cv::VideoCapture capture_;
};

VideoReader* OpenReader(const std::string& what, int api) {
  auto r = std::make_unique<CvReader>();
  return r->Open(what, api) ? r.release() : nullptr;
}

class CvWriter : public VideoWriter {
 public:
  bool Open(const std::string& path, const char* c, double fps, cv::Size size) {
    return writer_.open(path, cv::VideoWriter::fourcc(c[0], c[1], c[2], c[3]), fps, size) && writer_.isOpened();
  }
  void Write(const cv::Mat& frame) override { writer_.write(frame); }
  void Close() override { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

bool Encode(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>* bytes) {
  return cv::imencode(extension, image, *bytes);
}
cv::Mat ReadColor(const std::string& path) { return cv::imread(path, cv::IMREAD_COLOR); }
VideoReader* OpenFile(const std::string& path) { return OpenReader(path, cv::CAP_FFMPEG); }
VideoReader* OpenCamera(const std::string& device) { return OpenReader(device, cv::CAP_V4L2); }
VideoWriter* OpenWriter(const std::string& path, const char* fourcc, double fps, cv::Size size) {
  auto w = std::make_unique<CvWriter>();
  return w->Open(path, fourcc, fps, size) ? w.release() : nullptr;
}

const CodecsTable kTable = {kCodecsTableVersion, Encode, ReadColor, OpenFile, OpenCamera, OpenWriter};

}  // namespace
}  // namespace mearm::media

extern "C" __attribute__((visibility("default"))) const mearm::media::CodecsTable* mearm_media_codecs_table() {
  return &mearm::media::kTable;
}
