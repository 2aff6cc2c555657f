#pragma once
/// @file
/// The pinhole model of an MJCF camera, for pixel → table projection.

#include <string>

#include <mujoco/mujoco.h>

#include "vision/projection.h"

namespace mearm::sim {

/// Intrinsics from the camera's fovy and the image size (square pixels,
/// principal point at the centre), pose X_BC from the camera's frame in
/// `data` (OpenCV axes, cm). Throws SimError for an unknown camera.
vision::PinholeCamera CameraFromModel(const mjModel* model, const mjData* data, const std::string& camera,
                                      int width_px, int height_px);

}  // namespace mearm::sim
