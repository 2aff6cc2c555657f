#pragma once
/// @file
/// The cell a trial runs in: a scene (paper12, a random layout, an MJCF
/// file) or a layout JSON, as a loaded twin.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kinematics/arm_model.h"
#include "sim/scene.h"
#include "sim/twin.h"
#include "trial/trial_config.h"

namespace mearm::trial {

/// Loads the config's scene or layout (default paper12; "random" draws a
/// layout from its seed), or `given` when there is one; sets *name for logs.
/// Throws TrialError.
std::unique_ptr<sim::Twin> LoadCell(const TrialConfig& config, const kinematics::ArmModel& arm, std::string* name,
                                    const sim::Layout* given = nullptr);

/// The cell's objects outside the admitted area (sim/workspace.h), in words.
/// Throws TrialError "scene and layout: NAME: ..." (sim::NotAdmitted) naming
/// the first unless config.allow_unsortable, which returns them: the objects
/// the run expects to lose. `flag`: how the caller's user allows it.
std::vector<std::string> CheckAdmitted(const TrialConfig& config, const kinematics::ArmModel& arm, const sim::Twin& cell,
                                       const std::string& name, const std::string& flag = "allow_unsortable");

/// An empty cell (the arm, the table, the bins), for a twin that mirrors the
/// real arm.
std::unique_ptr<sim::Twin> LoadEmptyCell();

}  // namespace mearm::trial
