#include "vision/detector.h"

#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace mearm::vision {
namespace {

cv::Mat Table(cv::Scalar bgr = {128, 128, 128}) { return cv::Mat(480, 640, CV_8UC3, bgr); }

TEST(Classify, StandardHuesUnderTheDefaultProfile) {
  const Detector d(DefaultProfile());
  EXPECT_EQ(d.Classify(20, 20, 200), 1);   // red
  EXPECT_EQ(d.Classify(40, 160, 30), 2);   // green
  EXPECT_EQ(d.Classify(200, 50, 20), 3);   // blue
  EXPECT_EQ(d.Classify(128, 128, 128), 0); // grey
  EXPECT_EQ(d.Classify(70, 115, 160), 0);  // wood (hue ≈ 30°)
  EXPECT_EQ(d.Classify(5, 5, 15), 0);      // too dark
}

TEST(Classify, ThePaperProfileKeepsItsPrintedHues) {
  const Detector d(PaperProfile());
  EXPECT_EQ(d.Classify(20, 20, 200), 1);   // red, H = 0
  EXPECT_EQ(d.Classify(20, 200, 60), 3);   // H ≈ 107°, standard green: "blue" (90–120) in the paper's table
  EXPECT_EQ(d.Classify(200, 50, 20), 0);   // H ≈ 230°: no class in the paper's profile
}

TEST(Detector, FindsDrawnDiscsWithExactCentroids) {
  cv::Mat img = Table();
  cv::circle(img, {200, 150}, 16, {30, 30, 210}, cv::FILLED);
  cv::circle(img, {400, 300}, 16, {200, 60, 20}, cv::FILLED);
  cv::circle(img, {500, 100}, 16, {40, 170, 40}, cv::FILLED);
  const auto found = Detector(DefaultProfile()).Detect(img);
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].color, "red");
  EXPECT_NEAR(found[0].u_px, 200, 0.05);
  EXPECT_NEAR(found[0].v_px, 150, 0.05);
  EXPECT_EQ(found[1].color, "green");
  EXPECT_EQ(found[2].color, "blue");
  EXPECT_NEAR(found[2].u_px, 400, 0.05);
  EXPECT_NEAR(found[0].area_px, 3.14159 * 16 * 16, 60);
}

TEST(Detector, DropsRegionsUnderTheMinimumAreaAndSaltNoise) {
  cv::Mat img = Table();
  cv::circle(img, {300, 200}, 5, {30, 30, 210}, cv::FILLED);  // ≈ 80 px < 100
  std::mt19937_64 rng(3);
  for (int k = 0; k < 2000; ++k) {  // isolated saturated pixels
    img.at<cv::Vec3b>(static_cast<int>(rng() % 480), static_cast<int>(rng() % 640)) = cv::Vec3b(20, 20, 220);
  }
  EXPECT_TRUE(Detector(DefaultProfile()).Detect(img).empty());
}

TEST(Detector, IgnoresObjectsOutsideTheRegionOfInterest) {
  cv::Mat img = Table();
  cv::circle(img, {30, 240}, 16, {30, 30, 210}, cv::FILLED);  // in a bin, left of u = 72
  cv::circle(img, {300, 240}, 16, {30, 30, 210}, cv::FILLED);
  const auto found = Detector(DefaultProfile()).Detect(img);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0].u_px, 300, 0.05);
  EXPECT_EQ(DetectPlainOpenCV(img, DefaultProfile()).size(), 1u);
}

// The ROI selects blobs by centroid and never crops one: a disc straddling
// its edge, at every offset across it, is found whole (its centroid within
// 0.5 px of the disc's centre, its whole area) when its centroid lies
// inside, and not at all when outside — by both pipelines.
TEST(Detector, DiscsAcrossTheRoiEdgeAreTakenWholeOrNotAtAll) {
  const DetectionProfile profile = DefaultProfile();
  ASSERT_TRUE(profile.roi_px.has_value());
  const int edge = profile.roi_px->x;  // u = 88: the bins' side
  DetectionProfile whole = profile;
  whole.roi_px.reset();
  const Detector with_roi(profile), without(whole);
  int found = 0, refused = 0;
  for (int du = -20; du <= 20; ++du) {
    for (const int v : {60, 240, 420}) {
      cv::Mat img = Table();
      const cv::Point centre(edge + du, v);
      cv::circle(img, centre, 16, {30, 30, 210}, cv::FILLED);
      const std::vector<Detection> all = without.Detect(img);
      ASSERT_EQ(all.size(), 1u);
      const bool inside = all[0].u_px >= edge - 0.5;
      for (const std::vector<Detection>& d : {with_roi.Detect(img), DetectPlainOpenCV(img, profile)}) {
        if (!inside) {
          EXPECT_TRUE(d.empty()) << "du " << du;
          ++refused;
          continue;
        }
        ASSERT_EQ(d.size(), 1u) << "du " << du;
        EXPECT_NEAR(d[0].u_px, centre.x, 0.5) << "du " << du;
        EXPECT_NEAR(d[0].v_px, centre.y, 0.5) << "du " << du;
        EXPECT_EQ(d[0].area_px, all[0].area_px) << "du " << du;
        ++found;
      }
    }
  }
  EXPECT_GT(found, 100);
  EXPECT_GT(refused, 100);
}

TEST(Detector, MatchesThePlainPipelineOnNoisyFrames) {
  std::mt19937_64 rng(9);
  for (int frame = 0; frame < 10; ++frame) {
    cv::Mat img = Table({110, 120, 135});
    for (int k = 0; k < 12; ++k) {
      const cv::Point c(100 + static_cast<int>(rng() % 500), 30 + static_cast<int>(rng() % 420));
      const cv::Scalar colors[3] = {{30, 30, 200}, {40, 170, 40}, {200, 60, 20}};
      cv::circle(img, c, 14 + static_cast<int>(rng() % 5), colors[k % 3], cv::FILLED, cv::LINE_AA);
    }
    cv::Mat noise(img.size(), CV_8UC3);
    cv::randn(noise, 0, 6);
    img += noise;
    const auto a = Detector(DefaultProfile()).Detect(img);
    const auto b = DetectPlainOpenCV(img, DefaultProfile());
    ASSERT_EQ(a.size(), b.size()) << "frame " << frame;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].color, b[i].color);
      EXPECT_NEAR(a[i].u_px, b[i].u_px, 0.2);
      EXPECT_NEAR(a[i].v_px, b[i].v_px, 0.2);
    }
  }
}

TEST(Detector, RejectsBadFramesAndProfiles) {
  const Detector d(DefaultProfile());
  EXPECT_THROW(d.Detect(cv::Mat()), std::invalid_argument);
  EXPECT_THROW(d.Detect(cv::Mat(10, 10, CV_8UC1)), std::invalid_argument);
  DetectionProfile p = DefaultProfile();
  p.classes[0].hue_deg = {{350, 10}};
  try {
    Detector bad(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("classes[0] (red).hue_deg"), std::string::npos) << e.what();
  }
  p = DefaultProfile();
  p.median_kernel_px = 5;
  EXPECT_THROW(Detector{p}, std::invalid_argument);
}

}  // namespace
}  // namespace mearm::vision
