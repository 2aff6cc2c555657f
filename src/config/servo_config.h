#pragma once
/// @file
/// The sim backend's servo model from YAML (models/mearm/servos.yaml).

#include <array>
#include <string>

#include "config/arm_config.h"
#include "sim/servo_model.h"

namespace mearm::config {

/// One profile of a servos file (every servo and every field required).
/// Throws ConfigError naming the file, the line and the field.
std::array<sim::ServoParams, backend::kServoCount> LoadServoProfile(const std::string& path, const std::string& profile);

/// The shipped servos file in the source tree.
std::string ShippedServoConfigPath();

}  // namespace mearm::config
