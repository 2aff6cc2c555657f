#include "vision/projection.h"

#include <random>

#include <gtest/gtest.h>

namespace mearm::vision {
namespace {

TEST(LinearMapping, ReproducesAllTwelveRowsOfTable5) {
  struct Row {
    double u, v, x, y;
  };
  const Row rows[] = {{152.20, 148.73, -10.99, 49.70}, {316.04, 84.49, -0.75, 53.72}, {321.66, 271.90, -0.40, 42.01},
                      {457.26, 196.63, 8.08, 46.71},   {194.99, 83.06, -8.31, 53.81}, {254.80, 182.75, -4.57, 47.58},
                      {410.32, 89.99, 5.15, 53.38},    {515.76, 257.85, 11.74, 42.88}, {166.68, 239.52, -10.08, 44.03},
                      {360.53, 166.94, 2.03, 48.57},   {438.88, 286.18, 6.93, 41.11}, {522.39, 114.16, 12.15, 51.86}};
  const LinearMapping paper;
  for (const Row& r : rows) {
    const Eigen::Vector2d xy = paper.PixelToTable(r.u, r.v);
    EXPECT_NEAR(xy.x(), r.x, 0.01) << r.u;
    EXPECT_NEAR(xy.y(), r.y, 0.01) << r.v;
  }
}

TEST(Pinhole, OverheadCameraSeesTheTable5Area) {
  // 52 cm up with fovy 32.2°: the table plane spans 40 × 30 cm around (−0.5, 44).
  const PinholeCamera c = OverheadCamera({-0.5, 44, 52}, 32.2, 640, 480);
  Eigen::Vector3d p;
  ASSERT_TRUE(c.PixelToPlane(319.5, 239.5, 0.0, &p));
  EXPECT_NEAR(p.x(), -0.5, 1e-9);
  EXPECT_NEAR(p.y(), 44.0, 1e-9);
  ASSERT_TRUE(c.PixelToPlane(-0.5, -0.5, 0.0, &p));  // the frame's top-left corner
  EXPECT_NEAR(p.x(), -20.5, 0.02);
  EXPECT_NEAR(p.y(), 59.0, 0.02);
  // Close to the paper's mapping on the table plane, not at the objects' height.
  const LinearMapping paper;
  ASSERT_TRUE(c.PixelToPlane(100, 100, 0.0, &p));
  EXPECT_LT((p.head<2>() - paper.PixelToTable(100, 100)).norm(), 0.05);
}

TEST(Pinhole, PixelAndPointRoundTripWithDistortion) {
  PinholeCamera c = OverheadCamera({1, 40, 50}, 40, 640, 480);
  c.distortion = {-0.12, 0.03, 0.001, -0.0005, 0.0};
  Eigen::AngleAxisd tilt(0.05, Eigen::Vector3d(1, 1, 0).normalized());
  c.X_BC.linear() = tilt.toRotationMatrix() * c.X_BC.linear();
  std::mt19937_64 rng(5);
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d p(std::uniform_real_distribution<double>(-15, 15)(rng),
                            std::uniform_real_distribution<double>(30, 55)(rng), 0.5);
    Eigen::Vector2d uv;
    ASSERT_TRUE(c.PointToPixel(p, &uv));
    Eigen::Vector3d back;
    ASSERT_TRUE(c.PixelToPlane(uv.x(), uv.y(), 0.5, &back));
    ASSERT_LT((back - p).norm(), 1e-4);
  }
}

TEST(Pinhole, CylinderCentreUsesHalfItsHeight) {
  const PinholeCamera c = OverheadCamera({0, 44, 52}, 32.2, 640, 480);
  Eigen::Vector2d uv;
  ASSERT_TRUE(c.PointToPixel({10, 50, 0.5}, &uv));
  Eigen::Vector2d xy;
  ASSERT_TRUE(CylinderCentreOnTable(c, uv.x(), uv.y(), 1.0, &xy));
  EXPECT_NEAR(xy.x(), 10, 1e-9);
  EXPECT_NEAR(xy.y(), 50, 1e-9);
}

TEST(Pinhole, ValidationNamesTheField) {
  PinholeCamera c = OverheadCamera({0, 44, 52}, 32.2, 640, 480);
  c.fx_px = 0;
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  c = OverheadCamera({0, 44, 52}, 32.2, 640, 480);
  c.X_BC.linear() *= 2.0;
  try {
    c.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rotation_B_C"), std::string::npos);
  }
}

}  // namespace
}  // namespace mearm::vision
