// The error model: seeded draws of the configured size, each applied where it
// arises (the servo horns, the believed DH table and camera, lights, colours).
#include "sim/error_model.h"

#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "kinematics/forward_kinematics.h"
#include "sim/camera.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"

namespace mearm::sim {
namespace {

ErrorModel Paperish() {
  ErrorModel m;
  m.name = "test";
  m.joint_offset_std_deg = {0.4, 0.5, 0.6, 1.0, 1.0};
  m.link_length_std_cm = 0.05;
  m.camera.position_std_cm = 0.2;
  m.camera.rotation_std_deg = 0.2;
  m.camera.focal_std_pct = 0.3;
  m.camera.principal_point_std_px = 1.0;
  m.pixel_noise_std = 3.0;
  m.lux[0] = 500;
  m.lux[1] = 1000;
  m.color.hue_std_deg = 4;
  m.color.saturation_std = 0.05;
  m.color.value_std = 0.05;
  return m;
}

TEST(ErrorModel, NominalChangesNothing) {
  const ErrorModel nominal;
  const ErrorDraw d = DrawErrors(nominal, DrawArm(nominal, 42), 42);
  for (double v : d.joint_offset_deg) EXPECT_EQ(v, 0.0);
  for (double v : d.link_delta_cm) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(d.camera_offset_cm.norm() + d.camera_rotation_deg.norm() + d.camera_principal_offset_px.norm(), 0.0);
  EXPECT_EQ(d.camera_focal_scale, 1.0);
  EXPECT_EQ(d.lux, 750.0);
  const kinematics::ArmModel arm = kinematics::PaperArm();
  const kinematics::ArmModel believed = BelievedArm(arm, d);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(believed.dh[i].a_cm, arm.dh[i].a_cm);
  const vision::PinholeCamera cam = vision::OverheadCamera({-0.5, 44, 52}, 32.2, 640, 480);
  const vision::PinholeCamera same = BelievedCamera(cam, d);
  EXPECT_EQ(same.fx_px, cam.fx_px);
  EXPECT_TRUE(same.X_BC.isApprox(cam.X_BC, 0.0));
}

TEST(ErrorModel, SameSeedSameDrawAndEachSourceHasItsConfiguredSize) {
  ErrorModel m = Paperish();
  m.arm.joint_offset_deg = {0.2, -0.3, 0, 0, 0};  // the profile's own arm, drawn around
  m.arm.camera_focal_pct = 0.5;
  const ArmErrors arm_a = DrawArm(m, 7), arm_b = DrawArm(m, 7), arm_c = DrawArm(m, 8);
  EXPECT_EQ(arm_a, arm_b);
  EXPECT_NE(arm_a.joint_offset_deg, arm_c.joint_offset_deg);
  const ErrorDraw a = DrawErrors(m, arm_a, 7), b = DrawErrors(m, arm_a, 7), c = DrawErrors(m, arm_a, 8);
  EXPECT_EQ(a.joint_offset_deg, arm_a.joint_offset_deg);  // the trial runs on its arm, whatever its seed
  EXPECT_EQ(c.joint_offset_deg, arm_a.joint_offset_deg);
  EXPECT_EQ(a.lux, b.lux);
  EXPECT_EQ(a.pixel_noise_seed, b.pixel_noise_seed);
  EXPECT_NE(a.lux, c.lux);
  EXPECT_NE(a.color_seed, c.color_seed);
  // Sample means and standard deviations over 4000 arms (within 5%), and the trials' light.
  const int n = 4000;
  double off[3] = {0, 0, 0}, off_mean[3] = {0, 0, 0}, link = 0, cam = 0, focal = 0, lux_lo = 1e9, lux_hi = 0;
  for (int s = 0; s < n; ++s) {
    const ArmErrors arm = DrawArm(m, static_cast<std::uint64_t>(s));
    for (int i = 0; i < 3; ++i) {
      const double e = arm.joint_offset_deg[i] - m.arm.joint_offset_deg[i];
      off[i] += e * e;
      off_mean[i] += arm.joint_offset_deg[i] / n;
    }
    link += arm.link_delta_cm[2] * arm.link_delta_cm[2];
    cam += arm.camera_offset_cm[0] * arm.camera_offset_cm[0];
    const double f = DrawErrors(m, arm, 1).camera_focal_scale - 1.005;
    focal += f * f;
    const ErrorDraw d = DrawErrors(m, arm_a, static_cast<std::uint64_t>(s));
    lux_lo = std::min(lux_lo, d.lux);
    lux_hi = std::max(lux_hi, d.lux);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(std::sqrt(off[i] / n), m.joint_offset_std_deg[i], 0.05 * m.joint_offset_std_deg[i]);
    EXPECT_NEAR(off_mean[i], m.arm.joint_offset_deg[i], 0.04);  // around the profile's arm
  }
  EXPECT_NEAR(std::sqrt(link / n), 0.05, 0.0025);
  EXPECT_NEAR(std::sqrt(cam / n), 0.2, 0.01);
  EXPECT_NEAR(std::sqrt(focal / n), 0.003, 0.00015);
  EXPECT_GE(lux_lo, 500.0);
  EXPECT_LE(lux_hi, 1000.0);
  EXPECT_LT(lux_lo, 510.0);
  EXPECT_GT(lux_hi, 990.0);
}

TEST(ErrorModel, BelievedArmAndCameraAreOffByTheDraw) {
  ErrorDraw d;
  d.link_delta_cm = {0.1, 0, 0.2, 0, 0};  // the true d1 0.1 cm and a2 0.2 cm longer than the table
  const kinematics::ArmModel arm = kinematics::PaperArm();
  const kinematics::ArmModel believed = BelievedArm(arm, d);
  EXPECT_DOUBLE_EQ(believed.dh[0].d_cm, arm.dh[0].d_cm - 0.1);
  EXPECT_DOUBLE_EQ(believed.dh[1].a_cm, arm.dh[1].a_cm - 0.2);
  // The truth reaches further than the controller believes, at the initial pose.
  const Eigen::Vector3d p_true = kinematics::EndEffectorPosition(arm, arm.initial_q_rad);
  const Eigen::Vector3d p_believed = kinematics::EndEffectorPosition(believed, arm.initial_q_rad);
  EXPECT_NEAR((p_true - p_believed).norm(), 0.2, 0.11);

  // A calibration 0.5 cm off in x maps every pixel 0.5 cm off in x.
  d = ErrorDraw{};
  d.camera_offset_cm = {0.5, 0, 0};
  const vision::PinholeCamera truth = vision::OverheadCamera({-0.5, 44, 52}, 32.2, 640, 480);
  const vision::PinholeCamera belief = BelievedCamera(truth, d);
  Eigen::Vector2d uv;
  ASSERT_TRUE(truth.PointToPixel({3.0, 45.0, 0.0}, &uv));
  Eigen::Vector3d p;
  ASSERT_TRUE(belief.PixelToPlane(uv.x(), uv.y(), 0.0, &p));
  EXPECT_NEAR(p.x(), 3.5, 1e-9);
  EXPECT_NEAR(p.y(), 45.0, 1e-9);
  // 0.2° about the camera's x axis moves the table point by about 52 cm · 0.2° = 0.18 cm.
  d = ErrorDraw{};
  d.camera_rotation_deg = {0.2, 0, 0};
  ASSERT_TRUE(BelievedCamera(truth, d).PixelToPlane(uv.x(), uv.y(), 0.0, &p));
  EXPECT_NEAR((p - Eigen::Vector3d(3.0, 45.0, 0.0)).norm(), 52.0 * 0.2 * kinematics::kPi / 180, 0.01);
}

TEST(ErrorModel, AMountingOffsetMovesTheJointButNotTheServosReadback) {
  Layout layout;
  const auto twin = LoadLayoutScene(layout, "offset test");
  const kinematics::ArmModel arm = kinematics::PaperArm();
  twin->SetArmPose(HomePose(arm));
  SimBackend b(twin.get(), NominalServos(arm));
  b.SetMountingOffsets({1.5, 0, -1.0, 0, 0});
  b.Connect();
  const backend::ServoDegrees hold = {100, 90, -120, 30, 60};
  b.Arm(hold);
  b.Send(hold);
  b.Wait(1.0);
  const Eigen::Vector4d q = twin->ArmJointsRad();
  EXPECT_NEAR(kinematics::RadToDeg(q[0]), 101.5, 0.1);
  EXPECT_NEAR(kinematics::RadToDeg(q[2]), -121.0, 0.3);  // θ3 sags a little under gravity
  const backend::ServoReadback r = b.Read();
  EXPECT_NEAR(r.measured_deg[0], 100.0, 0.1);
}

TEST(ErrorModel, LightLevelAndObjectColoursOnTheScene) {
  Layout layout;
  layout.objects = {{"red", 0, 45}, {"green", 5, 45}, {"blue", -5, 45}};
  const ErrorModel m = Paperish();
  auto colours = [&](std::uint64_t seed, float* key_diffuse) {
    const auto twin = LoadLayoutScene(layout, "colour test");
    ErrorDraw d = DrawErrors(m, m.arm, seed);
    d.lux = 500;
    ApplyToScene(m, d, twin.get());
    const mjModel* model = twin->model();
    *key_diffuse = model->light_diffuse[3 * mj_name2id(model, mjOBJ_LIGHT, "key")];
    std::vector<float> rgb;
    for (const ObjectState& o : twin->Objects()) {
      const int g = model->body_geomadr[o.body_id];
      for (int k = 0; k < 3; ++k) rgb.push_back(model->geom_rgba[4 * g + k]);
    }
    return rgb;
  };
  float key = 0, key2 = 0;
  const std::vector<float> a = colours(3, &key), b = colours(3, &key2), c = colours(4, &key2);
  EXPECT_NEAR(key, 0.5f * 500 / 750, 1e-6);  // the shipped key light is 750 lux
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_GT(a[0], 0.5f);  // red stays red
  EXPECT_LT(a[1], 0.3f);
  EXPECT_GT(a[4], 0.35f);  // green stays green
  EXPECT_GT(a[8], 0.5f);  // blue stays blue
}

TEST(ErrorModel, UnusableParametersAreNamed) {
  ErrorModel m = Paperish();
  m.camera.position_std_cm = -1;
  try {
    m.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.position_std_cm"), std::string::npos) << e.what();
  }
  m = Paperish();
  m.lux[0] = 1200;
  EXPECT_THROW(m.Validate(), std::invalid_argument);
  // The arm's own values: finite, and no more than a built arm is off by.
  for (const auto& [field, value] : std::vector<std::pair<std::string, double>>{
           {"arm.joint_offset_deg.shoulder", std::nan("")}, {"arm.joint_offset_deg.shoulder", 11.0},
           {"arm.link_delta_cm[0]", -1.5}, {"arm.camera_focal_pct", INFINITY}}) {
    m = Paperish();
    if (field.find("joint") != std::string::npos) m.arm.joint_offset_deg[1] = value;
    if (field.find("link") != std::string::npos) m.arm.link_delta_cm[0] = value;
    if (field.find("focal") != std::string::npos) m.arm.camera_focal_pct = value;
    try {
      m.Validate();
      ADD_FAILURE() << field << " " << value;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("error profile test: " + field + " must be a finite number within"),
                std::string::npos)
          << e.what();
    }
  }
  m = Paperish();
  m.arm.joint_offset_deg[1] = -10.0;  // the edge itself is an arm
  EXPECT_NO_THROW(m.Validate());
  // The camera's sway: 0..2 deg on each axis, its ends included.
  for (const auto& [axis, value] : std::vector<std::pair<int, double>>{
           {0, -0.1}, {1, std::nan("")}, {1, INFINITY}, {0, 2.01}, {1, 1e300}}) {
    m = Paperish();
    m.camera_shake_std_deg[static_cast<std::size_t>(axis)] = value;
    try {
      m.Validate();
      ADD_FAILURE() << axis << " " << value;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("camera_shake_std_deg[" + std::to_string(axis) + "]"), std::string::npos)
          << e.what();
    }
  }
  m = Paperish();
  m.camera_shake_std_deg = {0.0, 2.0};
  EXPECT_NO_THROW(m.Validate());
}

TEST(ErrorModel, CameraShakeIsARouteSourceWithItsOwnStream) {
  ErrorModel m = Paperish();
  const ErrorDraw without = DrawErrors(m, m.arm, 7);
  m.camera_shake_std_deg = {0.1, 0.6};
  const ErrorDraw with = DrawErrors(m, m.arm, 7), other = DrawErrors(m, m.arm, 8);
  EXPECT_EQ(with.camera_shake_std_deg, m.camera_shake_std_deg);
  // A stream of its own: the other sources' draws stay as they were.
  EXPECT_EQ(with.pixel_noise_seed, without.pixel_noise_seed);
  EXPECT_EQ(with.servo_seed, without.servo_seed);
  EXPECT_EQ(with.color_seed, without.color_seed);
  EXPECT_EQ(with.lux, without.lux);
  EXPECT_EQ(with.camera_shake_seed, without.camera_shake_seed);  // derived from the trial's seed alone
  EXPECT_NE(with.camera_shake_seed, other.camera_shake_seed);
  EXPECT_NE(with.camera_shake_seed, with.pixel_noise_seed);
  // Not the arm's: the calibration the pipeline projects with is untouched.
  const vision::PinholeCamera cam = vision::OverheadCamera({-0.5, 44, 52}, 32.2, 640, 480);
  EXPECT_TRUE(BelievedCamera(cam, with).X_BC.isApprox(BelievedCamera(cam, without).X_BC, 0.0));
}

}  // namespace
}  // namespace mearm::sim
