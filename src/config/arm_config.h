#pragma once
/// @file
/// Loads the arm's kinematics and IK settings from YAML (models/mearm/arm.yaml).

#include <stdexcept>
#include <string>

#include "config/config_error.h"
#include "config/paths.h"
#include "control/sorting_controller.h"
#include "kinematics/arm_model.h"
#include "kinematics/ik_types.h"

namespace mearm::config {


struct ArmConfig {
  kinematics::ArmModel model = kinematics::PaperArm();
  kinematics::IkOptions ik{};
  /// The sorting controller's timings, angles and attempts (the file's
  /// `controller:` section; the colours and bins keep their defaults).
  control::SortingOptions sorting{};
};

/// Parses YAML text. The DH table is required, whole (4 rows of a_cm,
/// alpha_deg, d_cm, theta_offset_deg: a file is one arm's geometry); other
/// keys left out keep their defaults. Unknown or repeated keys, an empty
/// file and lengths no MeArm-class arm has are errors (a typo never passes
/// silently). `source` names the file in errors. Throws ConfigError.
ArmConfig ParseArmConfig(const std::string& yaml_text, const std::string& source);

/// Reads and parses a file. Throws ConfigError (also for a missing file).
ArmConfig LoadArmConfig(const std::string& path);


}  // namespace mearm::config
