#include "trial/cell.h"

#include "sim/scene.h"
#include "trial/run_trial.h"

namespace mearm::trial {

std::unique_ptr<sim::Twin> LoadCell(const TrialConfig& c, const kinematics::ArmModel& arm, std::string* name) {
  try {
    if (!c.layout.empty()) {
      *name = c.layout;
      return sim::LoadLayoutScene(sim::LoadLayout(c.layout), c.layout);
    }
    if (c.scene == "random") {
      *name = "random(seed " + std::to_string(c.seed) + ")";
      return sim::LoadLayoutScene(sim::RandomLayout(c.seed, arm), *name);
    }
    *name = c.scene.empty() ? "paper12" : c.scene;
    return sim::Twin::LoadFile(sim::ResolveScenePath(*name));
  } catch (const sim::SimError& e) {
    throw TrialError(e.what());
  }
}

std::unique_ptr<sim::Twin> LoadEmptyCell() { return sim::LoadLayoutScene(sim::Layout{}, "mirror"); }

}  // namespace mearm::trial
