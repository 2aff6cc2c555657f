#pragma once
/// @file
/// The model files a trial reads, through the generic YAML archive (each
/// struct's Serialize is its schema; every field is required): an error
/// profile (models/mearm/errors.yaml), a servo profile (servos.yaml), the
/// servo calibration (servo_calibration.yaml), a camera mount (sim/camera.h). Errors are config::ConfigError
/// naming the file, the line and the field.

#include <array>
#include <string>

#include "serial/serial_backend.h"
#include "sim/camera.h"
#include "sim/error_model.h"
#include "sim/servo_model.h"

namespace mearm::trial {

sim::ErrorModel LoadErrorProfile(const std::string& path, const std::string& profile);
std::array<sim::ServoParams, backend::kServoCount> LoadServoProfile(const std::string& path, const std::string& profile);
std::array<serial::JointCalibration, backend::kServoCount> LoadServoCalibration(const std::string& path);
/// Every field required; CameraMount::Validate's message names the file and line.
sim::CameraMount LoadCameraMount(const std::string& path);
/// `mount` as a file LoadCameraMount reads (12 significant digits).
std::string CameraMountYaml(const sim::CameraMount& mount);

}  // namespace mearm::trial
