// `mearm calibrate-errors`: fits values of the model files to a targets
// file by a compass search over campaigns of common random numbers
// (trial/calibrate.h); prints the loss per target and writes the profile.
#include <cstdio>
#include <iostream>
#include <memory>

#include "app/cli_common.h"
#include "cluster/job_place.h"
#include "trial/calibrate.h"
#include "trial/run_trial.h"

namespace mearm::app {

namespace {

struct CalibrateErrorsArgs {
  trial::CalibrationConfig calibration;
  CampaignBackendArgs backend;
  std::string seeds = "1-5";
};

std::uint64_t SeedNumber(const std::string& text, const std::string& list) {
  std::size_t used = 0;
  unsigned long long v = 0;
  try {
    if (text.empty() || text[0] == '-' || text[0] == '+') throw std::invalid_argument(text);
    v = std::stoull(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) {
    throw UsageError("calibrate-errors: --seeds '" + list + "': '" + text + "' is not a seed: give seeds as 1-5 or 1,3,7");
  }
  return v;
}

// "1-5", "1,3,7", "1-3,9": the seeds in the order given.
std::vector<std::uint64_t> ParseSeeds(const std::string& list) {
  std::vector<std::uint64_t> seeds;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t comma = std::min(list.find(',', begin), list.size());
    const std::string part = list.substr(begin, comma - begin);
    const std::size_t dash = part.find('-', 1);
    const std::uint64_t first = SeedNumber(part.substr(0, dash), list);
    const std::uint64_t last = dash == std::string::npos ? first : SeedNumber(part.substr(dash + 1), list);
    if (last < first || last - first >= static_cast<std::uint64_t>(trial::CalibrationConfig::kMaxSeeds)) {
      throw UsageError("calibrate-errors: --seeds '" + list + "': '" + part + "' must run upwards over at most " +
                       std::to_string(trial::CalibrationConfig::kMaxSeeds) + " seeds");
    }
    for (std::uint64_t s = first;; ++s) {
      seeds.push_back(s);
      if (s == last) break;
    }
    if (seeds.size() > static_cast<std::size_t>(trial::CalibrationConfig::kMaxSeeds)) break;  // the library names it
    begin = comma + 1;
  }
  return seeds;
}

ExitCode RunCalibrateErrors(const GlobalOptions& global, CalibrateErrorsArgs a) {
  trial::CalibrationConfig& c = a.calibration;
  c.campaign.arm_config = global.config_path;
  a.backend.Apply("calibrate-errors", &c.campaign);
  c.seeds = ParseSeeds(a.seeds);
  if (c.params.empty() && c.campaign.profile == "paper") c.params = trial::PaperFitParams();
  const cluster::JobPlace place = PlaceInJob("calibrate-errors");
  c.campaign.rank = place.rank;
  c.campaign.ranks = place.ranks;
  const trial::CalibrationOutcome o = trial::RunCalibration(
      c,
      [&](const trial::Candidate& k, int evaluations, double best_loss) {
        if (place.rank > 0) return;
        std::cerr << "mearm calibrate-errors: candidate " << k.index << " (stage " << k.stage << ", " << k.trials
                  << " trials x " << c.seeds.size() << " seeds):";
        for (const std::string& v : k.values) std::cerr << " " << v;
        std::fprintf(stderr, "  loss %.3f (best %.3f), %d of at most %d\n", k.loss, best_loss, evaluations,
                     c.max_evaluations);
      },
      [place] { return cluster::JoinMpiJob(place); });
  if (o.rank_share_only) return ExitCode::kOk;
  std::vector<std::string> names;
  for (const std::string& p : c.params) names.push_back(p.substr(0, p.find('=')));
  std::cout << trial::LossTable(o, names);
  std::fprintf(stderr, "mearm calibrate-errors: %.0f s\n", o.wall_s);
  const std::string& out = c.campaign.out;
  std::cerr << "results: " << out << "/calibration.json, " << out << "/evaluations.csv, " << out
            << "/loss.md, " << out << "/profile/ (the model files with the fitted values)\n";
  return ExitCode::kOk;
}

}  // namespace

void RegisterCalibrateErrorsCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<CalibrateErrorsArgs>();
  trial::CalibrationConfig& s = a->calibration;
  trial::CampaignConfig& c = s.campaign;
  c.out = "calibration_out";
  CLI::App* cmd = app.add_subcommand(
      "calibrate-errors",
      "Fit values of the model files (errors.*, servos.*, ...) to targets (models/mearm/paper_targets.yaml) by a "
      "compass search over Monte Carlo campaigns with common random numbers; prints the loss per target and writes "
      "the fitted files to OUT/profile/");
  cmd->add_option("--target", s.targets, "Targets file (default models/mearm/paper_targets.yaml)");
  cmd->add_option("--seeds", a->seeds, "Campaign seeds every candidate runs: 1-5 (default), 1,3,7 or 1-3,9");
  cmd->add_option("--param", s.params,
                  "NAME=LO:HI, a value to fit and the range to search (repeat; the search starts at the files' "
                  "value). Names as mearm sweep --list-params gives them, e.g. "
                  "servos.profiles.paper.shoulder.deadband_deg=0:4. Default, for --profile paper: its servos' "
                  "deadbands (base 0:2.4, shoulder 0:4.4, elbow 0:3), the shoulder's backlash (0:2) and the camera mount's "
                  "sway from frame to frame (camera_shake_std_deg[0] 0:1, [1] 0:1.5)");
  cmd->add_option("--trials", s.trials, "Trials a seed in the first stage (default 12; doubled each stage)");
  cmd->add_option("--stages", s.stages, "Stages of the search (default 2)");
  cmd->add_option("--max-evaluations", s.max_evaluations, "Candidates the search scores at most, all stages (default 50; then the files' values on the last stage's trials, to compare)");
  cmd->add_option("--min-step", s.min_step, "A stage ends when the step is below this fraction of each range (default 1/16)");
  cmd->add_option("--jobs", c.jobs, "Worker processes a campaign (default 1); the results do not depend on it");
  cmd->add_option("--profile", c.profile, "Error-model profile the campaigns run (default paper)");
  cmd->add_option("--area", c.area, "Where the random layouts draw: admitted (default) or paper");
  cmd->add_option("--per-color", c.per_color, "Objects of each colour in a random layout (default 4: the paper's 12; 1..30)");
  cmd->add_option("--errors-file", c.errors_file, "Error-model file to start from (default models/mearm/errors.yaml)");
  cmd->add_option("--servos", c.servo_file, "Servo model file to start from (default models/mearm/servos.yaml)");
  cmd->add_option("--out", c.out, "Folder for calibration.json, evaluations.csv, profile/ and the campaigns (default calibration_out)");
  a->backend.Register(cmd);
  cmd->add_flag("--resume", c.resume, "Finish a calibration in --out that was stopped (the search replays; finished campaigns are read back)");
  cmd->add_flag("--force", c.force, "Write into an --out holding other files");
  cmd->callback([a, &global, selected] { *selected = [a, &global] { return RunCalibrateErrors(global, *a); }; });
}

}  // namespace mearm::app
