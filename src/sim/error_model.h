#pragma once
/// @file
/// What makes the real arm miss: the twin's error model. A profile gives the
/// size of each error source (models/mearm/errors.yaml), at one of three
/// levels (models/mearm/ERRORS.md says why each is where it is):
///
/// - the *arm*, fixed while it stays built as it is (ArmErrors): each servo
///   horn's mounting offset after trimming (joint = servo + offset), the link
///   lengths against the DH table (the controller solves with the table, the
///   physics moves the true arm), the camera calibration against the true
///   camera. A profile is one arm (`arm`); its `*_std` fields say how arms
///   built alike differ, drawn by DrawArm for `montecarlo --arms K`;
/// - the *trial* (ErrorDraw): the light level, each object's colour, the
///   layout (the trial's seed);
/// - the *route*: servo command resolution, deadband and backlash as each
///   approach leaves them (a servo profile), pixel noise and the camera
///   mount's sway on every frame.
///
/// Gravity sag is not drawn: the physics has it (the servos' finite stiffness
/// in models/mearm/mearm.xml, about 0.2 cm down at the pick height).

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "backend/arm_backend.h"
#include "core/name_value.h"
#include "kinematics/arm_model.h"
#include "vision/projection.h"

namespace mearm::sim {

class Twin;

/// The camera calibration against the true camera, per trial.
struct CameraErrors {
  double position_std_cm = 0.0;         ///< each axis
  double rotation_std_deg = 0.0;        ///< about each axis
  double focal_std_pct = 0.0;           ///< fx and fy together
  double principal_point_std_px = 0.0;  ///< cx and cy each
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(position_std_cm));
    a->Visit(MEARM_NVP(rotation_std_deg));
    a->Visit(MEARM_NVP(focal_std_pct));
    a->Visit(MEARM_NVP(principal_point_std_px));
  }
};

/// Per object: hue (degrees), saturation and value (0..1) against its material.
struct ColorErrors {
  double hue_std_deg = 0.0, saturation_std = 0.0, value_std = 0.0;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(hue_std_deg));
    a->Visit(MEARM_NVP(saturation_std));
    a->Visit(MEARM_NVP(value_std));
  }
};

/// One arm's own errors, fixed for all its trials.
struct ArmErrors {
  /// Per servo (θ1, θ2, θ3, gripper pitch, gripper): the horn's mounting offset.
  std::array<double, backend::kServoCount> joint_offset_deg{};
  std::array<double, 5> link_delta_cm{};        ///< d1, a1, a2, a3, a4: true minus table
  std::array<double, 3> camera_offset_cm{};     ///< calibration minus truth, base frame
  std::array<double, 3> camera_rotation_deg{};  ///< the calibration's extra rotation about camera x, y, z
  double camera_focal_pct = 0.0;                ///< the calibration's fx and fy against the truth's
  std::array<double, 2> camera_principal_offset_px{};  ///< the calibration's cx, cy minus the truth's
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(joint_offset_deg));
    a->Visit(MEARM_NVP(link_delta_cm));
    a->Visit(MEARM_NVP(camera_offset_cm));
    a->Visit(MEARM_NVP(camera_rotation_deg));
    a->Visit(MEARM_NVP(camera_focal_pct));
    a->Visit(MEARM_NVP(camera_principal_offset_px));
  }
  /// Throws std::invalid_argument naming the field (prefix + its name) when a
  /// value is not finite or beyond what a built arm could be off by.
  void Validate(const std::string& prefix) const;
  bool operator==(const ArmErrors&) const = default;
};

/// The size of every error source; zero everywhere is the nominal twin.
/// One profile of models/mearm/errors.yaml (its schema is Serialize).
struct ErrorModel {
  std::string name = "nominal";           ///< the profile's name (not in the file: its key)
  std::string servo_profile = "nominal";  ///< a profile of models/mearm/servos.yaml
  /// The profile's own arm: every trial of a campaign runs on it unless
  /// `--arms K` draws K arms around it.
  ArmErrors arm;
  /// How arms built alike differ (DrawArm), per servo (θ1, θ2, θ3, gripper
  /// pitch, gripper): standard deviation of the horn's mounting offset.
  std::array<double, backend::kServoCount> joint_offset_std_deg{};
  /// Likewise of each DH length (d1, a1..a4) against the table.
  double link_length_std_cm = 0.0;
  /// Likewise of the camera calibration against the true camera.
  CameraErrors camera;
  /// Gaussian noise on every pixel and channel of every frame, 8-bit levels.
  double pixel_noise_std = 0.0;
  /// The camera mount's sway, every frame: the true camera turns by N(0, σ)
  /// about its own x axis (σ [0]: the table's y in the picture) and y axis
  /// ([1]: the table's x), the calibration stays (RenderedCamera::SetShake).
  std::array<double, 2> camera_shake_std_deg{};
  /// Light level [min, max], uniform per trial; the shipped lights are 750 lux.
  std::array<double, 2> lux{750.0, 750.0};
  ColorErrors color;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(servo_profile));
    a->Visit(MEARM_NVP(arm));
    a->Visit(MEARM_NVP(joint_offset_std_deg));
    a->Visit(MEARM_NVP(link_length_std_cm));
    a->Visit(MEARM_NVP(camera));
    a->Visit(MEARM_NVP(pixel_noise_std));
    a->Visit(MEARM_NVP(camera_shake_std_deg));
    a->Visit(MEARM_NVP(lux));
    a->Visit(MEARM_NVP(color));
  }
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// One trial's errors: its arm's, and its own drawn from its seed.
struct ErrorDraw {
  std::uint64_t seed = 0;  ///< the trial's
  int arm_index = 0;       ///< its arm in the campaign (arms.csv)
  backend::ServoDegrees joint_offset_deg{};
  std::array<double, 5> link_delta_cm{};  ///< d1, a1, a2, a3, a4: true minus table
  Eigen::Vector3d camera_offset_cm = Eigen::Vector3d::Zero();   ///< calibration minus truth, base frame
  Eigen::Vector3d camera_rotation_deg = Eigen::Vector3d::Zero();  ///< calibration's extra rotation (camera x, y, z)
  double camera_focal_scale = 1.0;
  Eigen::Vector2d camera_principal_offset_px = Eigen::Vector2d::Zero();
  double pixel_noise_std = 0.0;
  std::uint64_t pixel_noise_seed = 0;
  std::array<double, 2> camera_shake_std_deg{};
  std::uint64_t camera_shake_seed = 0;  ///< each frame's sway (RenderedCamera::SetShake)
  double lux = 750.0;
  std::uint64_t color_seed = 0;
  std::uint64_t servo_seed = 0;  ///< where each motion's servos stop within their bands (ServoModel::Seed)
};

/// An arm drawn around the profile's own (`model.arm` plus a normal draw of
/// each `*_std`), from the arm's seed. The same seed gives the same arm.
ArmErrors DrawArm(const ErrorModel& model, std::uint64_t arm_seed);

/// Every error of one trial on `arm`: the arm's, and the trial's own (light,
/// colours, the pixel noise's seed) drawn from `trial_seed`.
ErrorDraw DrawErrors(const ErrorModel& model, const ArmErrors& arm, std::uint64_t trial_seed);

/// The arm the controller believes in, for a true arm `truth`: the physics
/// (the shipped MJCF) is the true arm, so the table the controller solves
/// with is off by −link_delta.
kinematics::ArmModel BelievedArm(const kinematics::ArmModel& truth, const ErrorDraw& draw);

/// The calibration the pipeline projects with, for the true camera `truth`.
vision::PinholeCamera BelievedCamera(const vision::PinholeCamera& truth, const ErrorDraw& draw);

/// The trial's light level (every light scaled by lux / 750) and each
/// object's colour (an HSV jitter of its material's colour) on a loaded twin.
void ApplyToScene(const ErrorModel& model, const ErrorDraw& draw, Twin* twin);

}  // namespace mearm::sim
