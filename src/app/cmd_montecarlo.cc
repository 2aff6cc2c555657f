// `mearm montecarlo` and `mearm report`: the trial library's campaigns from
// the command line.
#include <unistd.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "app/cli_common.h"
#include "app/progress.h"
#include "cluster/job_place.h"
#include "config/paths.h"
#include "trial/campaign.h"
#include "trial/merge.h"
#include "trial/report.h"
#include "trial/run_trial.h"
#include "trial/targets.h"

namespace mearm::app {

namespace {

struct McArgs {
  trial::CampaignConfig campaign;
  std::string trials_range;  ///< "A:B", or "" for the whole campaign
  CampaignBackendArgs backend;
  bool json = false;
};

// "A:B" into the campaign's slice (checked against --trials by Validate).
void SetTrialsRange(const std::string& text, trial::CampaignConfig* c) {
  if (text.empty()) return;
  const std::size_t colon = text.find(':');
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 7 || part.find_first_not_of("0123456789") != std::string::npos) {
      throw UsageError("montecarlo: --trials-range '" + text + "' must be A:B, two trial numbers (trials A..B-1 of --trials)");
    }
    return std::stoi(part);
  };
  if (colon == std::string::npos) number("");
  c->range_first = number(text.substr(0, colon));
  c->range_end = number(text.substr(colon + 1));
  if (c->range_end == 0) {  // 0 would read as the whole campaign
    throw UsageError("montecarlo: --trials-range " + text + " must be A:B with 0 <= A < B <= --trials " +
                     std::to_string(c->trials));
  }
}

// --arms K --trials N: N trials on each of K arms, K·N in all.
void PerArm(trial::CampaignConfig* c) {
  if (c->arms <= 0) return;  // 0 (the profile's arm) or a negative one Validate refuses
  if (c->trials < 1 || c->arms > trial::CampaignConfig::kMaxArms ||
      static_cast<long long>(c->trials) * c->arms > trial::CampaignConfig::kMaxTrials) {
    throw UsageError("montecarlo: --arms " + std::to_string(c->arms) + " --trials " + std::to_string(c->trials) +
                     ": --trials is per arm, and the arms' trials together must be 1.." +
                     std::to_string(trial::CampaignConfig::kMaxTrials));
  }
  c->trials *= c->arms;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Workers(const trial::CampaignConfig& c) {
  if (c.ranks > 1) return std::to_string(c.ranks) + " MPI ranks";
  return std::to_string(c.jobs) + (c.jobs == 1 ? " job" : " jobs");
}

ExitCode RunMonteCarlo(const GlobalOptions& global, McArgs a) {
  trial::CampaignConfig& c = a.campaign;
  c.arm_config = global.config_path;
  PerArm(&c);
  SetTrialsRange(a.trials_range, &c);
  a.backend.Apply("montecarlo", &c);
  const cluster::JobPlace place = PlaceInJob("montecarlo");
  c.rank = place.rank;
  c.ranks = place.ranks;
  CampaignProgressBar bar(isatty(2));
  bool opened = false;
  const trial::CampaignOutcome o = trial::RunCampaign(
      c,
      [&](int done, int total, int resumed_from, double elapsed_s) {
        if (!opened) {
          opened = true;
          std::cerr << "mearm montecarlo: " << total << " trials"
                    << (c.IsSlice() ? " (" + std::to_string(c.First()) + ".." + std::to_string(c.End() - 1) + " of " +
                                          std::to_string(c.trials) + ")"
                                    : std::string())
                    << ", seed " << c.seed << ", profile " << c.profile
                    << (c.arms > 0 ? ", " + std::to_string(c.arms) + " arms drawn around it" : std::string())
                    << ", area " << c.area
                    << (c.per_color != 4 ? ", " + std::to_string(c.per_color) + " of each colour" : std::string())
                    << (c.backend == trial::Backend::kHil ? ", backend hil" : "") << ", " << Workers(c)
                    << (resumed_from ? ", resuming at trial " + std::to_string(resumed_from) : "") << "\n";
          return;
        }
        bar.Update(done, total, resumed_from, elapsed_s);
      },
      [place] { return cluster::JoinMpiJob(place); });
  if (o.stopped_by_rank0) return ExitCode::kUsage;  // rank 0 said why
  if (o.rank_share_only) return ExitCode::kOk;       // rank 0 writes and prints
  for (const std::string& note : o.notes) std::cerr << "mearm montecarlo: resumed: " << note << "\n";
  if (a.json) std::cout << ReadText(c.out + "/summary.json");
  std::cerr << "results: " << c.out << "/routes.csv, " << c.out << "/trials.csv, " << c.out << "/arms.csv, " << c.out << "/summary.json, "
            << c.out << "/report.html\n";
  if (o.report_incomplete.empty()) return ExitCode::kOk;
  std::cerr << "mearm montecarlo: " << o.report_incomplete << "\n";
  return ExitCode::kFailed;
}

struct TargetsArgs {
  std::string file;                    ///< "": models/mearm/paper_targets.yaml
  std::vector<std::string> campaigns;  ///< DIR or DIR=HEADING
};

// `mearm targets`: each campaign's figures against the targets, a Markdown table on stdout.
ExitCode RunTargets(const TargetsArgs& a) {
  const trial::Targets targets = trial::LoadTargets(a.file.empty() ? config::ShippedPaperTargetsPath() : a.file);
  std::vector<std::pair<std::string, nlohmann::ordered_json>> campaigns;
  for (const std::string& arg : a.campaigns) {
    const std::size_t eq = arg.find('=');
    const std::string dir = arg.substr(0, eq), heading = eq == std::string::npos ? dir : arg.substr(eq + 1);
    const std::string path = dir + "/summary.json";
    std::ifstream in(path);
    if (!in) throw UsageError("targets: " + path + ": cannot read: give a montecarlo --out folder (or mearm report it first)");
    try {
      campaigns.emplace_back(heading, nlohmann::ordered_json::parse(in));
    } catch (const nlohmann::json::exception&) {
      throw UsageError("targets: " + path + ": not the JSON a campaign writes: run mearm report " + dir);
    }
  }
  bool all_met = false;
  std::cout << trial::TargetsTable(targets, campaigns, &all_met);
  return all_met ? ExitCode::kOk : ExitCode::kFailed;
}

}  // namespace

void RegisterMonteCarloCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<McArgs>();
  trial::CampaignConfig& c = a->campaign;
  CLI::App* mc = app.add_subcommand("montecarlo", "Run seeded random sorting trials and their error statistics "
                                                  "(the paper's Tables 8 and 9, the Weibull fit)");
  mc->add_option("--trials", c.trials, "Number of trials (default 100); per arm with --arms");
  mc->add_option("--arms", c.arms,
                 "K: K arms drawn around the profile's own (its arm-level uncertainty, arms.csv), --trials on each; "
                 "0 (the default): every trial on the profile's arm");
  mc->add_option("--seed", c.seed, "Campaign seed: trial i draws from its own stream of it (recorded)");
  mc->add_option("--jobs", c.jobs,
                 "Worker processes (default 1); the results do not depend on it. Over machines: mpirun -n R mearm "
                 "montecarlo ..., one rank a core, no --jobs (README: Campaigns over many machines)");
  mc->add_option("--profile", c.profile,
                 "Error-model profile, one arm: paper (default, the paper's arm as fitted), sourced, or nominal (no errors)");
  mc->add_option("--area", c.area,
                 "Where the random layouts draw: admitted (default: the whole admitted area, README: the workspace) "
                 "or paper (the box [-11, 17] x [32, 57] cm of earlier campaigns, for comparison)");
  mc->add_option("--per-color", c.per_color, "Objects of each colour in a random layout (default 4: the paper's 12; 1..30)");
  mc->add_option("--errors-file", c.errors_file, "Error-model file (default models/mearm/errors.yaml)");
  mc->add_option("--servos", c.servo_file, "Servo model file (default models/mearm/servos.yaml)");
  mc->add_option("--detection", c.detection, "Detection profile: default, paper, or a YAML file (recorded)");
  mc->add_option("--camera-mount", c.camera_mount,
                 "Hang the overhead camera as this YAML says (position_cm, fovy_deg, yaw/tilt/roll_deg; default: "
                 "the scene's); layouts and admission stay the scene camera's");
  mc->add_option("--out", c.out, "Folder for routes.csv, trials.csv, summary.json (default montecarlo_out)");
  mc->add_option("--trials-range", a->trials_range,
                 "A:B: run trials A..B-1 of the --trials campaign into --out, a slice for `mearm merge` (a cluster's "
                 "job array; README: Campaigns over many machines)");
  a->backend.Register(mc);
  mc->add_flag("--resume", c.resume, "Finish a campaign in --out that was stopped");
  mc->add_flag("--force", c.force,
               "Write into an --out holding other files, or start a stopped campaign there again (its trials are lost)");
  mc->add_flag("--json", a->json, "Print summary.json on stdout");
  mc->callback([a, &global, selected] { *selected = [a, &global] { return RunMonteCarlo(global, *a); }; });

  auto m = std::make_shared<trial::MergeConfig>();
  CLI::App* merge = app.add_subcommand("merge", "Join the slices of one campaign (montecarlo --trials-range) into the "
                                                "campaign a run in one piece writes");
  merge->add_option("slices", m->slices, "The slices' --out folders")->required();
  merge->add_option("--out", m->out, "The campaign's folder")->required();
  merge->add_flag("--force", m->force, "Write into an --out holding other files");
  merge->callback([m, &global, selected] {
    *selected = [m, &global] {
      const trial::MergeOutcome o = trial::MergeCampaigns(*m, global.LoadConfig());
      std::cerr << "merge: " << m->slices.size() << " slices, " << o.trials << " trials: " << m->out << "/routes.csv, "
                << m->out << "/trials.csv, " << m->out << "/summary.json, " << m->out << "/report.html\n";
      if (o.report_incomplete.empty()) return ExitCode::kOk;
      std::cerr << "mearm merge: " << o.report_incomplete << "\n";
      return ExitCode::kFailed;
    };
  });

  auto tg = std::make_shared<TargetsArgs>();
  CLI::App* targets = app.add_subcommand(
      "targets", "Campaigns' figures against targets (the paper's, models/mearm/paper_targets.yaml): a Markdown table "
                 "on stdout; exit 1 when a figure misses its band");
  targets->add_option("--target", tg->file, "Targets file (default models/mearm/paper_targets.yaml)");
  targets->add_option("campaigns", tg->campaigns, "montecarlo --out folders, each DIR or DIR=HEADING")->required();
  targets->callback([tg, selected] { *selected = [tg] { return RunTargets(*tg); }; });

  auto dir = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand("report", "Rebuild a campaign's summary.json, plots and report.html from its CSVs");
  report->add_option("dir", *dir, "The montecarlo --out folder")->required();
  report->callback([dir, &global, selected] {
    *selected = [dir, &global] {
      const std::string incomplete = trial::WriteReport(*dir, global.LoadConfig());
      std::cerr << "report: " << *dir << "/report.html\n";
      if (incomplete.empty()) return ExitCode::kOk;
      std::cerr << "mearm report: " << incomplete << "\n";
      return ExitCode::kFailed;
    };
  });
}

}  // namespace mearm::app
