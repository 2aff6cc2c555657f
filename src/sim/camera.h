#pragma once
/// @file
/// The pinhole model of an MJCF camera, for pixel → table projection.

#include <array>
#include <string>

#include <mujoco/mujoco.h>

#include "core/name_value.h"
#include "vision/projection.h"

namespace mearm::sim {

class Twin;

/// Where a world-fixed camera hangs and how wide it sees: its centre in the
/// base frame, and its rotation from looking straight down (image x along
/// base +x, image up along base +y) as R = Rz(yaw) Rx(tilt) Ry(roll).
/// A camera mount file (`--camera-mount`, the sweep's `camera.*`) is this
/// struct in YAML (Serialize is its schema).
struct CameraMount {
  std::array<double, 3> position_cm{};
  double fovy_deg = 0;
  double yaw_deg = 0, tilt_deg = 0, roll_deg = 0;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(position_cm));
    a->Visit(MEARM_NVP(fovy_deg));
    a->Visit(MEARM_NVP(yaw_deg));
    a->Visit(MEARM_NVP(tilt_deg));
    a->Visit(MEARM_NVP(roll_deg));
  }
  /// Throws std::invalid_argument naming the field: a value not finite, the
  /// camera at or below the table, fovy outside (0, 180), |tilt| or |roll| ≥ 90°
  /// (the camera would not look down at the table).
  void Validate() const;
};

/// The mount of `camera` in `model` (a camera fixed to the world). Throws
/// SimError for an unknown camera or one that moves with a body.
CameraMount MountOf(const mjModel* model, const std::string& camera);

/// Moves `camera` of `twin` to `mount` (its model's pose and fovy, then the
/// twin's kinematics), so the renderer and CameraFromModel see it there.
/// Throws SimError as MountOf.
void SetMount(const CameraMount& mount, const std::string& camera, Twin* twin);

/// Intrinsics from the camera's fovy and the image size (square pixels,
/// principal point at the centre), pose X_BC from the camera's frame in
/// `data` (OpenCV axes, cm). Throws SimError for an unknown camera.
vision::PinholeCamera CameraFromModel(const mjModel* model, const mjData* data, const std::string& camera,
                                      int width_px, int height_px);

}  // namespace mearm::sim
