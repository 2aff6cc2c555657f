#include "app/scene_arg.h"

#include "app/cli_common.h"
#include "sim/scene.h"

namespace mearm::app {

std::unique_ptr<sim::Twin> LoadSceneArg(const std::string& command, const std::string& scene,
                                        const std::string& layout, std::uint64_t seed,
                                        const kinematics::ArmModel& arm, std::string* name) {
  if (!scene.empty() && !layout.empty()) throw UsageError(command + ": give --scene or --layout, not both");
  try {
    if (!layout.empty()) {
      *name = layout;
      return sim::LoadLayoutScene(sim::LoadLayout(layout), layout);
    }
    if (scene == "random") {
      *name = "random(seed " + std::to_string(seed) + ")";
      return sim::LoadLayoutScene(sim::RandomLayout(seed, arm), *name);
    }
    *name = scene.empty() ? "paper12" : scene;
    return sim::Twin::LoadFile(sim::ResolveScenePath(*name));
  } catch (const sim::SimError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace mearm::app
