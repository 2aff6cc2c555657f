#pragma once
// The --scene / --layout choice shared by render and sort.

#include <cstdint>
#include <memory>
#include <string>

#include "kinematics/arm_model.h"
#include "sim/twin.h"

namespace mearm::app {

/// Loads `--scene NAME|FILE.xml` (default paper12; "random" draws a layout
/// from `seed`) or `--layout FILE.json`. Sets *name for logs. Throws
/// UsageError with the file and the problem.
std::unique_ptr<sim::Twin> LoadSceneArg(const std::string& command, const std::string& scene,
                                        const std::string& layout, std::uint64_t seed,
                                        const kinematics::ArmModel& arm, std::string* name);

}  // namespace mearm::app
