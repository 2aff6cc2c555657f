#include "trial/cell.h"

#include "sim/scene.h"
#include "sim/workspace.h"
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

std::vector<std::string> CheckAdmitted(const TrialConfig& c, const kinematics::ArmModel& arm, const sim::Twin& cell,
                                       const std::string& name) {
  std::vector<std::string> lost;
  for (const sim::LayoutProblem& p : sim::FindLayoutProblems(cell, arm, "overhead")) lost.push_back(p.ToString());
  if (!lost.empty() && !c.allow_unsortable) {
    throw TrialError("scene and layout: " + name + ": " + lost.front() +
                     (lost.size() > 1 ? " (and " + std::to_string(lost.size() - 1) + " more)" : "") +
                     ": move it into the admitted area (README: the workspace), or allow_unsortable for a test of a failure");
  }
  return lost;
}

std::unique_ptr<sim::Twin> LoadEmptyCell() { return sim::LoadLayoutScene(sim::Layout{}, "mirror"); }

}  // namespace mearm::trial
