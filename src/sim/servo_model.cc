#include "sim/servo_model.h"

#include "stats/seeding.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mearm::sim {

void ServoParams::Validate(const std::string& name) const {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument((name.empty() ? "" : "servo " + name + ": ") + what);
  };
  if (!(std::isfinite(min_deg) && std::isfinite(max_deg) && min_deg < max_deg)) fail("need min_deg < max_deg");
  // Each within what a hobby servo could be: beyond, a typo (1e300, .inf) and not a servo.
  if (!(max_speed_deg_s > 0 && max_speed_deg_s <= 10000)) fail("max_speed_deg_s must be within (0, 10000]");
  if (!(resolution_deg >= 0 && resolution_deg <= 10)) fail("resolution_deg must be within 0..10");
  if (!(deadband_deg >= 0 && deadband_deg <= 20)) fail("deadband_deg must be within 0..20");
  if (!(backlash_deg >= 0 && backlash_deg <= 20)) fail("backlash_deg must be within 0..20");
  if (!(stop_std_deg >= 0 && stop_std_deg <= 10)) fail("stop_std_deg must be within 0..10");
}

ServoModel::ServoModel(const std::array<ServoParams, backend::kServoCount>& params) : params_(params) {
  for (int i = 0; i < backend::kServoCount; ++i) {
    params_[i].Validate(std::to_string(i + 1));
    half_band_deg_[i] = 0.5 * params_[i].deadband_deg;
  }
  Seed(0);
}

void ServoModel::Seed(std::uint64_t seed) {
  for (int i = 0; i < backend::kServoCount; ++i) stop_rng_[i].seed(stats::DeriveSeed(seed, static_cast<std::uint64_t>(i)));
}

double ServoModel::DrawHalfBand(int i) {
  const ServoParams& p = params_[i];
  if (p.stop_std_deg == 0.0) return 0.5 * p.deadband_deg;  // no draw: the stream is left alone
  return 0.5 * p.deadband_deg + std::abs(std::normal_distribution<double>(0.0, p.stop_std_deg)(stop_rng_[i]));
}

void ServoModel::Reset(const backend::ServoDegrees& deg) {
  for (int i = 0; i < backend::kServoCount; ++i) {
    const double d = std::clamp(deg[i], params_[i].min_deg, params_[i].max_deg);
    target_[i] = horn_[i] = output_[i] = d;
    moving_[i] = false;
  }
}

backend::ServoDegrees ServoModel::SetTarget(const backend::ServoDegrees& target_deg) {
  for (int i = 0; i < backend::kServoCount; ++i) {
    const ServoParams& p = params_[i];
    double t = std::clamp(target_deg[i], p.min_deg, p.max_deg);
    if (p.resolution_deg > 0) {
      t = std::round(t / p.resolution_deg) * p.resolution_deg;
      // Rounding may step past a travel limit that is not on the grid.
      if (t > p.max_deg) t -= p.resolution_deg;
      if (t < p.min_deg) t += p.resolution_deg;
    }
    target_[i] = t;
  }
  return target_;
}

const backend::ServoDegrees& ServoModel::Advance(double dt_s) {
  for (int i = 0; i < backend::kServoCount; ++i) {
    const ServoParams& p = params_[i];
    const double error = target_[i] - horn_[i];
    if (!moving_[i] && std::abs(error) > half_band_deg_[i]) {  // starts: where this motion stops is drawn
      moving_[i] = true;
      half_band_deg_[i] = DrawHalfBand(i);
    }
    if (moving_[i] && std::abs(error) <= half_band_deg_[i]) moving_[i] = false;
    if (moving_[i]) {
      const double step = p.max_speed_deg_s * dt_s;
      horn_[i] += std::clamp(error, -step, step);
    }
    const double half_play = 0.5 * p.backlash_deg;
    output_[i] = std::clamp(output_[i], horn_[i] - half_play, horn_[i] + half_play);
  }
  return output_;
}

std::array<ServoParams, backend::kServoCount> NominalServos(const kinematics::ArmModel& arm) {
  std::array<ServoParams, backend::kServoCount> s;
  for (int i = 0; i < 3; ++i) {
    s[i].min_deg = kinematics::RadToDeg(arm.joint_limits_rad[i].lo);
    s[i].max_deg = kinematics::RadToDeg(arm.joint_limits_rad[i].hi);
    s[i].max_speed_deg_s = 400.0;  // RDS3135: about 0.15 s per 60° at 6 V
  }
  s[backend::Index(backend::Servo::kGripperPitch)] = {-70.0, 40.0, 353.0, 0.0, 0.0, 0.0};  // MG996R: 0.17 s per 60°
  // The claw through its linkage: 60° the paper's open, 90° the pads' whole travel (sim::GripperDegToHalfGapM).
  s[backend::Index(backend::Servo::kGripper)] = {0.0, 90.0, 353.0, 0.0, 0.0, 0.0};
  return s;
}

}  // namespace mearm::sim
