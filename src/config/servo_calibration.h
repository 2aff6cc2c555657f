#pragma once
/// @file
/// Degrees ↔ pulse per joint of the real arm, from YAML
/// (models/mearm/servo_calibration.yaml).

#include <array>
#include <string>

#include "serial/serial_backend.h"

namespace mearm::config {

using ServoCalibration = std::array<serial::JointCalibration, backend::kServoCount>;

/// Every joint and field required; throws ConfigError naming the file, line and field.
ServoCalibration LoadServoCalibration(const std::string& path);
std::string ShippedServoCalibrationPath();

}  // namespace mearm::config
