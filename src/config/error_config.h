#pragma once
/// @file
/// The twin's error model from YAML (models/mearm/errors.yaml).

#include <string>

#include "sim/error_model.h"

namespace mearm::config {

/// One profile of an error-model file (every field required). Throws
/// ConfigError naming the file, the line and the field.
sim::ErrorModel LoadErrorProfile(const std::string& path, const std::string& profile);

/// The shipped error-model file in the source tree.
std::string ShippedErrorConfigPath();

}  // namespace mearm::config
