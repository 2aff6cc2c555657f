#include "sim/error_model.h"

#include "core/units.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "sim/twin.h"
#include "stats/seeding.h"

namespace mearm::sim {

namespace {

constexpr double kShippedLux = 750.0;

void NonNegative(double v, const std::string& field) {
  if (!(v >= 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(field + " must be a finite number >= 0, got " + std::to_string(v));
  }
}

std::string Num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// HSV (h in degrees, s and v in 0..1) from and to RGB in 0..1.
std::array<double, 3> RgbToHsv(const float* rgb) {
  const double r = rgb[0], g = rgb[1], b = rgb[2];
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  double h = 0.0;
  if (d > 0) {
    if (mx == r) h = 60.0 * std::fmod((g - b) / d + 6.0, 6.0);
    else if (mx == g) h = 60.0 * ((b - r) / d + 2.0);
    else h = 60.0 * ((r - g) / d + 4.0);
  }
  return {h, mx > 0 ? d / mx : 0.0, mx};
}

std::array<double, 3> HsvToRgb(double h, double s, double v) {
  h = std::fmod(std::fmod(h, 360.0) + 360.0, 360.0);
  const double c = v * s, x = c * (1 - std::abs(std::fmod(h / 60.0, 2.0) - 1)), m = v - c;
  const int sector = static_cast<int>(h / 60.0) % 6;
  const double table[6][3] = {{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}};
  return {table[sector][0] + m, table[sector][1] + m, table[sector][2] + m};
}

}  // namespace

void ErrorModel::Validate() const {
  const std::string p = "error profile " + name + ": ";
  for (int i = 0; i < backend::kServoCount; ++i) {
    NonNegative(joint_offset_std_deg[i], p + "joint_offset_std_deg." + backend::kServoNames[i]);
  }
  NonNegative(link_length_std_cm, p + "link_length_std_cm");
  NonNegative(camera.position_std_cm, p + "camera.position_std_cm");
  NonNegative(camera.rotation_std_deg, p + "camera.rotation_std_deg");
  NonNegative(camera.focal_std_pct, p + "camera.focal_std_pct");
  NonNegative(camera.principal_point_std_px, p + "camera.principal_point_std_px");
  NonNegative(pixel_noise_std, p + "pixel_noise_std");
  for (int i = 0; i < 2; ++i) {
    const std::string field = p + "camera_shake_std_deg[" + std::to_string(i) + "]";
    NonNegative(camera_shake_std_deg[i], field);
    if (camera_shake_std_deg[i] > 2.0) {
      throw std::invalid_argument(field + " must be at most 2 deg (a mount swaying further loses the table), got " +
                                  Num(camera_shake_std_deg[i]));
    }
  }
  NonNegative(color.hue_std_deg, p + "color.hue_std_deg");
  NonNegative(color.saturation_std, p + "color.saturation_std");
  NonNegative(color.value_std, p + "color.value_std");
  if (!(lux[0] > 0.0) || !(lux[1] >= lux[0]) || !std::isfinite(lux[1])) {
    throw std::invalid_argument(p + "lux must be [min, max] with 0 < min <= max, got [" + std::to_string(lux[0]) +
                                ", " + std::to_string(lux[1]) + "]");
  }
  if (camera.focal_std_pct >= 20.0) throw std::invalid_argument(p + "camera.focal_std_pct must be below 20");
  arm.Validate(p + "arm.");
}

void ArmErrors::Validate(const std::string& p) const {
  auto within = [&](double v, double limit, const std::string& field, const char* unit) {
    if (!std::isfinite(v) || std::abs(v) > limit) {
      throw std::invalid_argument(p + field + " must be a finite number within +-" + Num(limit) + " " + unit + ", got " + Num(v));
    }
  };
  for (int i = 0; i < backend::kServoCount; ++i) {
    within(joint_offset_deg[i], 10.0, std::string("joint_offset_deg.") + backend::kServoNames[i], "deg");
  }
  for (int i = 0; i < 5; ++i) within(link_delta_cm[i], 1.0, "link_delta_cm[" + std::to_string(i) + "]", "cm");
  for (int i = 0; i < 3; ++i) {
    within(camera_offset_cm[i], 5.0, "camera_offset_cm[" + std::to_string(i) + "]", "cm");
    within(camera_rotation_deg[i], 5.0, "camera_rotation_deg[" + std::to_string(i) + "]", "deg");
  }
  within(camera_focal_pct, 19.0, "camera_focal_pct", "%");
  for (int i = 0; i < 2; ++i) {
    within(camera_principal_offset_px[i], 50.0, "camera_principal_offset_px[" + std::to_string(i) + "]", "px");
  }
}

ArmErrors DrawArm(const ErrorModel& m, std::uint64_t seed) {
  // One stream per source, so that adding a source leaves the others' draws alone.
  auto normal = [&](std::uint64_t stream, double std_dev, int k) {
    if (std_dev == 0.0) return 0.0;
    std::mt19937_64 rng(stats::DeriveSeed(seed, stream * 16 + static_cast<std::uint64_t>(k)));
    return std::normal_distribution<double>(0.0, std_dev)(rng);
  };
  ArmErrors a = m.arm;
  for (int i = 0; i < backend::kServoCount; ++i) a.joint_offset_deg[i] += normal(1, m.joint_offset_std_deg[i], i);
  for (int i = 0; i < 5; ++i) a.link_delta_cm[i] += normal(2, m.link_length_std_cm, i);
  for (int i = 0; i < 3; ++i) {
    a.camera_offset_cm[i] += normal(3, m.camera.position_std_cm, i);
    a.camera_rotation_deg[i] += normal(4, m.camera.rotation_std_deg, i);
  }
  a.camera_focal_pct += normal(5, m.camera.focal_std_pct, 0);
  for (int i = 0; i < 2; ++i) a.camera_principal_offset_px[i] += normal(6, m.camera.principal_point_std_px, i);
  return a;
}

ErrorDraw DrawErrors(const ErrorModel& m, const ArmErrors& arm, std::uint64_t seed) {
  ErrorDraw d;
  d.seed = seed;
  std::copy(arm.joint_offset_deg.begin(), arm.joint_offset_deg.end(), d.joint_offset_deg.begin());
  d.link_delta_cm = arm.link_delta_cm;
  d.camera_offset_cm = Eigen::Vector3d(arm.camera_offset_cm.data());
  d.camera_rotation_deg = Eigen::Vector3d(arm.camera_rotation_deg.data());
  d.camera_focal_scale = 1.0 + arm.camera_focal_pct / 100.0;
  d.camera_principal_offset_px = Eigen::Vector2d(arm.camera_principal_offset_px.data());
  d.pixel_noise_std = m.pixel_noise_std;
  d.pixel_noise_seed = stats::DeriveSeed(seed, 7 * 16);
  d.camera_shake_std_deg = m.camera_shake_std_deg;
  d.camera_shake_seed = stats::DeriveSeed(seed, 11 * 16);
  std::mt19937_64 lux_rng(stats::DeriveSeed(seed, 8 * 16));
  d.lux = m.lux[0] == m.lux[1] ? m.lux[0] : std::uniform_real_distribution<double>(m.lux[0], m.lux[1])(lux_rng);
  d.color_seed = stats::DeriveSeed(seed, 9 * 16);
  d.servo_seed = stats::DeriveSeed(seed, 10 * 16);
  return d;
}

kinematics::ArmModel BelievedArm(const kinematics::ArmModel& truth, const ErrorDraw& draw) {
  kinematics::ArmModel believed = truth;
  believed.dh[0].d_cm -= draw.link_delta_cm[0];
  for (int i = 0; i < 4; ++i) believed.dh[i].a_cm -= draw.link_delta_cm[1 + i];
  return believed;
}

vision::PinholeCamera BelievedCamera(const vision::PinholeCamera& truth, const ErrorDraw& draw) {
  vision::PinholeCamera c = truth;
  const Eigen::Vector3d r = draw.camera_rotation_deg.unaryExpr([](double deg) { return DegToRad(deg); });
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  c.X_BC.linear() = truth.X_BC.linear() * R;
  c.X_BC.translation() = truth.X_BC.translation() + draw.camera_offset_cm;
  c.fx_px *= draw.camera_focal_scale;
  c.fy_px *= draw.camera_focal_scale;
  c.cx_px += draw.camera_principal_offset_px.x();
  c.cy_px += draw.camera_principal_offset_px.y();
  return c;
}

void ApplyToScene(const ErrorModel& m, const ErrorDraw& draw, Twin* twin) {
  mjModel* model = const_cast<mjModel*>(twin->model());
  const float scale = static_cast<float>(draw.lux / kShippedLux);
  if (scale != 1.0f) {
    for (int i = 0; i < 3 * model->nlight; ++i) model->light_diffuse[i] *= scale;
    for (int i = 0; i < 3; ++i) {
      model->vis.headlight.ambient[i] *= scale;
      model->vis.headlight.diffuse[i] *= scale;
    }
  }
  if (m.color.hue_std_deg == 0.0 && m.color.saturation_std == 0.0 && m.color.value_std == 0.0) return;
  std::mt19937_64 rng(draw.color_seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (const ObjectState& o : twin->Objects()) {
    // Drawn in body order, three numbers an object, whatever its colour.
    const double dh = m.color.hue_std_deg * n01(rng), ds = m.color.saturation_std * n01(rng), dv = m.color.value_std * n01(rng);
    for (int g = model->body_geomadr[o.body_id]; g < model->body_geomadr[o.body_id] + model->body_geomnum[o.body_id];
         ++g) {
      const int mat = model->geom_matid[g];
      const float* base = mat >= 0 ? model->mat_rgba + 4 * mat : model->geom_rgba + 4 * g;
      const std::array<double, 3> hsv = RgbToHsv(base);
      const std::array<double, 3> rgb =
          HsvToRgb(hsv[0] + dh, std::clamp(hsv[1] + ds, 0.0, 1.0), std::clamp(hsv[2] + dv, 0.0, 1.0));
      // A geom colour other than MuJoCo's default (0.5, 0.5, 0.5, 1) takes
      // precedence over its material's; the rest of the material stays.
      for (int k = 0; k < 3; ++k) model->geom_rgba[4 * g + k] = static_cast<float>(rgb[k]);
      model->geom_rgba[4 * g + 3] = base[3];
    }
  }
}

}  // namespace mearm::sim
