// `mearm sweep`: what-if curves, one campaign per point over values of the
// model files (trial/sweep.h).
#include <unistd.h>

#include <iostream>

#include "app/cli_common.h"
#include "app/progress.h"
#include "cluster/job_place.h"
#include "trial/run_trial.h"
#include "trial/sweep.h"

namespace mearm::app {

namespace {

struct SweepArgs {
  trial::SweepConfig sweep;
  CampaignBackendArgs backend;
  bool list = false;
};

ExitCode RunSweepCommand(const GlobalOptions& global, SweepArgs a) {
  trial::SweepConfig& s = a.sweep;
  s.campaign.arm_config = global.config_path;
  a.backend.Apply("sweep", &s.campaign);
  if (a.list) {
    for (const std::string& name : trial::SweepParamNames(s.campaign)) std::cout << name << "\n";
    return ExitCode::kOk;
  }
  const cluster::JobPlace place = PlaceInJob("sweep");
  s.campaign.rank = place.rank;
  s.campaign.ranks = place.ranks;
  CampaignProgressBar bar(isatty(2));
  int shown = -1;
  const trial::SweepOutcome o = trial::RunSweep(s, [&](int point, int points, int done, int total, double elapsed_s) {
    if (point != shown) {
      shown = point;
      bar = CampaignProgressBar(isatty(2));
      std::cerr << "mearm sweep: point " << point + 1 << " of " << points << ", " << total
                << (total == 1 ? " trial" : " trials") << ", seed " << s.campaign.seed
                << (s.campaign.ranks > 1 ? ", " + std::to_string(s.campaign.ranks) + " MPI ranks" : std::string()) << "\n";
      return;
    }
    bar.Update(done, total, 0, elapsed_s);
  }, [place] { return cluster::JoinMpiJob(place); });
  if (o.stopped_by_rank0) return ExitCode::kUsage;  // rank 0 said why
  if (o.rank_share_only) return ExitCode::kOk;       // rank 0 writes and prints
  const std::string& out = s.campaign.out;
  std::cerr << "results: " << out << "/points.csv, " << out << "/report.html, " << out << "/point_000 ... point_"
            << (o.points - 1 < 100 ? (o.points - 1 < 10 ? "00" : "0") : "") << o.points - 1 << "\n";
  for (const std::string& line : o.incomplete) std::cerr << "mearm sweep: " << line << "\n";
  return o.incomplete.empty() ? ExitCode::kOk : ExitCode::kFailed;
}

}  // namespace

void RegisterSweepCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<SweepArgs>();
  trial::SweepConfig& s = a->sweep;
  trial::CampaignConfig& c = s.campaign;
  c.out = "sweep_out";
  CLI::App* sw = app.add_subcommand(
      "sweep", "What-if curves: one Monte Carlo campaign per point of a grid over values of the model files "
               "(errors.*, servos.*, arm.*, detection.*, camera.*), with common random numbers and 95% intervals over trials");
  sw->add_option("--param", s.params,
                 "NAME=V1,V2,... (repeat for a grid; the last varies fastest); NAME=LO:HI with --random. NAME is a "
                 "value's path in its file: errors.profiles.paper.camera.position_std_cm, "
                 "servos.profiles.paper.shoulder.deadband_deg, arm.ik.kp, detection.min_area_px, camera.position_cm[2] (every "
                 "name: --list-params)");
  sw->add_option("--random", s.random_points, "K points drawn uniformly in the --param ranges (from --seed)");
  sw->add_option("--trials", c.trials, "Trials a point (default 100)");
  sw->add_option("--seed", c.seed, "The campaign seed every point runs (common random numbers; recorded)");
  sw->add_option("--jobs", c.jobs, "Worker processes (default 1); the results do not depend on it");
  sw->add_option("--profile", c.profile, "Error-model profile (default paper)");
  sw->add_option("--area", c.area, "Where the random layouts draw: admitted (default) or paper");
  sw->add_option("--per-color", c.per_color, "Objects of each colour in a random layout (default 4: the paper's 12; 1..30)");
  sw->add_option("--errors-file", c.errors_file, "Error-model file (default models/mearm/errors.yaml)");
  sw->add_option("--servos", c.servo_file, "Servo model file (default models/mearm/servos.yaml)");
  sw->add_option("--detection", c.detection, "Detection profile every point starts from: default, paper, or a YAML file");
  sw->add_option("--camera-mount", c.camera_mount, "Camera mount YAML every point starts from (default: the scene's)");
  sw->add_option("--out", c.out, "Folder for points.csv, report.html and the points' campaigns (default sweep_out)");
  a->backend.Register(sw);
  sw->add_flag("--resume", c.resume, "Finish a sweep in --out that was stopped (each point's campaign resumes)");
  sw->add_flag("--force", c.force, "Write into an --out holding other files");
  sw->add_flag("--list-params", a->list, "Print every name --param takes, and exit");
  sw->callback([a, &global, selected] { *selected = [a, &global] { return RunSweepCommand(global, *a); }; });
}

}  // namespace mearm::app
