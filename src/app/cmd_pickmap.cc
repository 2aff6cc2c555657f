// `mearm pickmap`: the trial library's pick map from the command line.
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "app/cli_common.h"
#include "app/progress.h"
#include "trial/pickmap.h"

namespace mearm::app {

namespace {

std::string Percent(int n, int of) {
  char text[64];
  std::snprintf(text, sizeof text, "%.1f%% (%d of %d points)", of ? 100.0 * n / of : 0.0, n, of);
  return text;
}

ExitCode RunPickmapCommand(const GlobalOptions& global, trial::PickmapConfig c) {
  c.arm_config = global.config_path;
  try {
    c.Validate();  // before the banner: a bad option is the one line
  } catch (const std::invalid_argument& e) {
    throw UsageError("pickmap: " + std::string(e.what()));
  }
  CampaignProgressBar bar(isatty(2));
  const trial::PickmapResult r = trial::RunPickmap(c, [&](int done, int total, double elapsed_s) {
    if (done > 0) return bar.Update(done, total, 0, elapsed_s);
    // The banner once every input is checked: a bad one is the only line.
    std::cerr << "mearm pickmap: " << total << " trials: profile " << c.profile << ", " << c.step_cm << " cm grid, "
              << (c.color.empty() ? std::string("each colour") : c.color) << ", " << c.SeedsPerPoint()
              << (c.SeedsPerPoint() == 1 ? " trial" : " trials") << " a point, seed " << c.seed
              << (c.neighbours ? ", with neighbours" : "") << ", " << c.jobs << (c.jobs == 1 ? " job" : " jobs") << "\n";
  });
  int knocked = 0;
  for (const trial::PickmapPoint& p : r.points) knocked += p.neighbours_moved;
  std::cout << "pickable: " << Percent(r.pickable_admitted, r.admitted_points) << " of the admitted area, "
            << Percent(r.pickable_view, r.view_points) << " of the view\n";
  if (c.neighbours) std::cout << "neighbours knocked out of place: " << knocked << "\n";
  std::fprintf(stderr, "results: %s/pickmap.csv, %s/pickmap.png, %s/pickmap.json (%.1f s wall)\n", c.out.c_str(),
               c.out.c_str(), c.out.c_str(), r.wall_s);
  return ExitCode::kOk;
}

}  // namespace

void RegisterPickmapCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto c = std::make_shared<trial::PickmapConfig>();
  CLI::App* pm = app.add_subcommand(
      "pickmap", "Pick and place one object at every grid point of the camera's view by the whole closed loop, and "
                 "map where the arm sorts (pickmap.csv, a heat map PNG, the pickable fractions)");
  pm->add_option("--profile", c->profile, "Error-model profile: nominal (default, no errors), paper or sourced");
  pm->add_option("--errors-file", c->errors_file, "Error-model file (default models/mearm/errors.yaml)");
  pm->add_option("--step-cm", c->step_cm, "Grid spacing on the table, cm, in [0.25, 10] (default 1)");
  pm->add_option("--seeds", c->seeds, "Trials a point and colour (default 1 for nominal, 3 otherwise)");
  pm->add_option("--seed", c->seed, "Seed: trial k draws its errors from its own stream of it (recorded)");
  pm->add_option("--jobs", c->jobs, "Worker processes (default 1); the map does not depend on it");
  pm->add_option("--color", c->color, "Map one colour (red, green or blue) instead of each");
  pm->add_flag("--neighbours", c->neighbours,
               "Four objects 1 cm (edge to edge) beside the one picked; count those knocked out of place");
  pm->add_option("--approach-cm", c->approach_cm,
                 "How high above the pick the gripper arm swings down, cm, in [0, 10] (default 5; 0: the paper's "
                 "sequence, swung at the pick height)");
  pm->add_option("--out", c->out, "Folder for pickmap.csv, pickmap.png, pickmap.json (default pickmap_out)");
  pm->add_flag("--force", c->force, "Write into an --out holding other files");
  pm->callback([c, &global, selected] { *selected = [c, &global] { return RunPickmapCommand(global, *c); }; });
}

}  // namespace mearm::app
