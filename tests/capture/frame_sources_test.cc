#include "capture/frame_sources.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace mearm::capture {
namespace {

namespace fs = std::filesystem;

// A frame whose top-left pixel's blue level says which one it is.
cv::Mat Numbered(int i, int w = 64, int h = 48) {
  cv::Mat m(h, w, CV_8UC3, cv::Scalar(10, 20, 30));
  m.at<cv::Vec3b>(0, 0) = cv::Vec3b(static_cast<uchar>(40 * i), 0, 0);
  return m;
}
int Number(const cv::Mat& m) { return m.at<cv::Vec3b>(0, 0)[0] / 40; }

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ErrorOf(const std::string& spec, const CameraOptions& o = {}) {
  try {
    auto source = OpenCamera(spec, o);
    source->Capture();
  } catch (const CameraError& e) {
    return e.what();
  }
  return "";
}

TEST(FrameSources, AFolderReplaysItsFramesInNameOrderThenHoldsTheLast) {
  const std::string dir = FreshDir("replay_folder");
  // Written out of order; frame_0010 sorts after frame_0002.
  for (int i : {2, 0, 1}) cv::imwrite(dir + "/frame_000" + std::to_string(i) + ".png", Numbered(i));
  cv::imwrite(dir + "/frame_0010.png", Numbered(3));
  std::ofstream(dir + "/calibration.yaml") << "not a frame\n";
  auto source = OpenCamera(dir);
  auto* replay = dynamic_cast<ReplaySource*>(source.get());
  ASSERT_NE(replay, nullptr);
  EXPECT_EQ(replay->recorded(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(Number(source->Capture()), i);
  EXPECT_EQ(replay->repeats_past_end(), 0);
  EXPECT_EQ(Number(source->Capture()), 3);
  EXPECT_EQ(Number(source->Capture()), 3);
  EXPECT_EQ(replay->repeats_past_end(), 2);
  EXPECT_FALSE(IsLiveCamera(dir));
}

TEST(FrameSources, AnImageIsTheSameFrameEveryTime) {
  const std::string dir = FreshDir("replay_image");
  cv::imwrite(dir + "/table.png", Numbered(5));
  auto source = OpenCamera(dir + "/table.png");
  const cv::Mat a = source->Capture(), b = source->Capture();
  EXPECT_EQ(Number(a), 5);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(dynamic_cast<ReplaySource*>(source.get())->repeats_past_end(), 1);
}

TEST(FrameSources, AVideoPlaysFrameByFrameThenHoldsTheLast) {
  const std::string path = FreshDir("replay_video") + "/trial.avi";
  {
    cv::VideoWriter w(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    for (int i = 0; i < 4; ++i) {
      cv::Mat f(48, 64, CV_8UC3, cv::Scalar(40.0 * i, 40.0 * i, 40.0 * i));  // JPEG keeps flat levels
      w.write(f);
    }
  }
  auto source = OpenCamera(path, {.width_px = 64, .height_px = 48});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(cv::mean(source->Capture())[0], 40.0 * i, 3.0) << "frame " << i;
  EXPECT_NEAR(cv::mean(source->Capture())[0], 120.0, 3.0);
  auto* replay = dynamic_cast<ReplaySource*>(source.get());
  EXPECT_EQ(replay->recorded(), 4u);
  EXPECT_EQ(replay->repeats_past_end(), 1);
}

TEST(FrameSources, FramesOfAnotherSizeThanTheCalibrationAreRefusedNamingBoth) {
  const std::string dir = FreshDir("replay_size");
  cv::imwrite(dir + "/frame_0000.png", Numbered(0, 64, 48));
  const std::string e = ErrorOf(dir, {.width_px = 640, .height_px = 480});
  EXPECT_NE(e.find("64x48"), std::string::npos) << e;
  EXPECT_NE(e.find("640x480"), std::string::npos) << e;
}

TEST(FrameSources, MissingCamerasFilesAndEmptyFoldersAreNamed) {
  EXPECT_NE(ErrorOf("/nonexistent/frames").find("/nonexistent/frames: no such file or folder"), std::string::npos);
  EXPECT_NE(ErrorOf(FreshDir("replay_empty")).find("no frames in the folder"), std::string::npos);
  // No camera 93 here: named, with where to look, before OpenCV is asked.
  EXPECT_TRUE(IsLiveCamera("93"));
  EXPECT_TRUE(IsLiveCamera("/dev/video93"));
  EXPECT_NE(ErrorOf("93").find("/dev/video93: no such device"), std::string::npos) << ErrorOf("93");
  const std::string junk = FreshDir("replay_junk") + "/notes.txt";
  std::ofstream(junk) << "hello\n";
  EXPECT_NE(ErrorOf(junk).find("cannot open it as a video"), std::string::npos) << ErrorOf(junk);
  const std::string bad_png = FreshDir("replay_badpng") + "/x.png";
  std::ofstream(bad_png) << "not a png\n";
  EXPECT_NE(ErrorOf(bad_png).find("not an image"), std::string::npos);
}

class Counting : public backend::FrameSource {
 public:
  std::string name() const override { return "counting"; }
  cv::Mat Capture() override { return Numbered(n_++); }

 private:
  int n_ = 0;
};

TEST(FrameSources, ARecordingIsReplayedFrameForFrame) {
  const std::string dir = FreshDir("recorded");
  cv::imwrite(dir + "/frame_0007.png", Numbered(6));  // an earlier, longer recording's frame
  Counting live;
  {
    RecordingSource rec(&live, dir);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(Number(rec.Capture()), i);
    EXPECT_EQ(rec.saved(), 3);
    EXPECT_TRUE(fs::exists(rec.FramePath(2)));
  }
  EXPECT_FALSE(fs::exists(dir + "/frame_0007.png"));
  auto replay = OpenCamera(dir);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(Number(replay->Capture()), i);
  EXPECT_EQ(dynamic_cast<ReplaySource*>(replay.get())->recorded(), 3u);
}

}  // namespace
}  // namespace mearm::capture
