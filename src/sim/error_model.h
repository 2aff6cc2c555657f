#pragma once
/// @file
/// What makes the real arm miss: the twin's error model. A profile gives the
/// size of each error source (models/mearm/errors.yaml); each trial draws its
/// own errors from its own seeded stream (ErrorDraw), and applies them where
/// they arise on the real cell:
///
/// - servos: command resolution, deadband, backlash (a servo profile);
/// - each servo horn mounted off by a calibration offset (joint = servo + offset);
/// - the arm's link lengths off the DH table by a tolerance (the controller
///   solves with the table, the physics moves the true arm);
/// - the camera calibration off the camera's true pose and intrinsics;
/// - pixel noise on every frame; light level; each object's colour.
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

/// The size of every error source; zero everywhere is the nominal twin.
/// One profile of models/mearm/errors.yaml (its schema is Serialize).
struct ErrorModel {
  std::string name = "nominal";           ///< the profile's name (not in the file: its key)
  std::string servo_profile = "nominal";  ///< a profile of models/mearm/servos.yaml
  /// Per servo (θ1, θ2, θ3, gripper pitch, gripper): standard deviation of the
  /// horn's mounting offset, drawn once per trial.
  std::array<double, backend::kServoCount> joint_offset_std_deg{};
  /// Standard deviation of each DH length (d1, a1..a4) against the table.
  double link_length_std_cm = 0.0;
  CameraErrors camera;
  /// Gaussian noise on every pixel and channel of every frame, 8-bit levels.
  double pixel_noise_std = 0.0;
  /// Light level [min, max], uniform per trial; the shipped lights are 750 lux.
  std::array<double, 2> lux{750.0, 750.0};
  ColorErrors color;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(servo_profile));
    a->Visit(MEARM_NVP(joint_offset_std_deg));
    a->Visit(MEARM_NVP(link_length_std_cm));
    a->Visit(MEARM_NVP(camera));
    a->Visit(MEARM_NVP(pixel_noise_std));
    a->Visit(MEARM_NVP(lux));
    a->Visit(MEARM_NVP(color));
  }
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

/// One trial's errors, drawn from its seed.
struct ErrorDraw {
  std::uint64_t seed = 0;
  backend::ServoDegrees joint_offset_deg{};
  std::array<double, 5> link_delta_cm{};  ///< d1, a1, a2, a3, a4: true minus table
  Eigen::Vector3d camera_offset_cm = Eigen::Vector3d::Zero();   ///< calibration minus truth, base frame
  Eigen::Vector3d camera_rotation_deg = Eigen::Vector3d::Zero();  ///< calibration's extra rotation (camera x, y, z)
  double camera_focal_scale = 1.0;
  Eigen::Vector2d camera_principal_offset_px = Eigen::Vector2d::Zero();
  double pixel_noise_std = 0.0;
  std::uint64_t pixel_noise_seed = 0;
  double lux = 750.0;
  std::uint64_t color_seed = 0;
};

/// Draws every error of one trial. The same seed gives the same draw.
ErrorDraw DrawErrors(const ErrorModel& model, std::uint64_t seed);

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
