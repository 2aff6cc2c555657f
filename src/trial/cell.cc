#include "trial/cell.h"

#include "sim/scene.h"
#include "sim/workspace.h"
#include "trial/run_trial.h"

namespace mearm::trial {

std::unique_ptr<sim::Twin> LoadCell(const TrialConfig& c, const kinematics::ArmModel& arm, std::string* name,
                                    const sim::Layout* given) {
  try {
    if (given) {
      *name = "a layout of " + std::to_string(given->objects.size()) + " objects";
      return sim::LoadLayoutScene(*given, *name);
    }
    if (!c.layout.empty()) {
      *name = c.layout;
      return sim::LoadLayoutScene(sim::LoadLayout(c.layout), c.layout);
    }
    if (c.scene == "random") {
      *name = "random(seed " + std::to_string(c.seed) + ")";
      if (c.area != "admitted") *name += " in the paper's area";
      if (c.per_color != 4) *name += ", " + std::to_string(c.per_color) + " of each colour";
      sim::RandomLayoutOptions o;
      o.area = *sim::ParseLayoutArea(c.area);
      o.per_color = c.per_color;
      return sim::LoadLayoutScene(sim::RandomLayout(c.seed, arm, o), *name);
    }
    *name = c.scene.empty() ? "paper12" : c.scene;
    return sim::Twin::LoadFile(sim::ResolveScenePath(*name));
  } catch (const sim::SimError& e) {
    throw TrialError(e.what());
  }
}

std::vector<std::string> CheckAdmitted(const TrialConfig& c, const kinematics::ArmModel& arm, const sim::Twin& cell,
                                       const std::string& name, const std::string& flag) {
  std::vector<sim::LayoutProblem> problems;
  try {
    problems = sim::FindLayoutProblems(cell, arm, "overhead");
  } catch (const sim::SimError& e) {  // the cell's camera: bad input
    throw TrialError("scene and layout: " + name + ": " + e.what());
  }
  if (!problems.empty() && !c.allow_unsortable) throw TrialError("scene and layout: " + sim::NotAdmitted(problems, name, flag));
  std::vector<std::string> lost;
  for (const sim::LayoutProblem& p : problems) lost.push_back(p.ToString());
  return lost;
}

std::unique_ptr<sim::Twin> LoadEmptyCell() { return sim::LoadLayoutScene(sim::Layout{}, "mirror"); }

}  // namespace mearm::trial
