// `mearm montecarlo`: many seeded random trials, their routes appended trial
// by trial, and the campaign's statistics.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/campaign.h"
#include "app/report.h"
#include "app/cli_common.h"
#include "app/trial_runner.h"
#include "config/error_config.h"
#include "config/servo_config.h"
#include "config/vision_config.h"
#include "sim/scene.h"
#include "stats/seeding.h"

namespace mearm::app {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct McArgs {
  int trials = 100;
  std::uint64_t seed = 1;
  int jobs = 1;
  std::string profile = "paper";
  std::string errors_file;  // default: the shipped models/mearm/errors.yaml
  std::string out = "montecarlo_out";
  bool resume = false;
  bool json = false;
};

std::string PartialPath(const std::string& dir, int trial) {
  char name[64];
  std::snprintf(name, sizeof name, "/.partial/trial_%06d.csv", trial);
  return dir + name;
}

// One trial: its trials.csv line, then its routes.csv lines.
std::string RunOneTrial(const config::ArmConfig& cfg, const TrialSetup& base, std::uint64_t campaign_seed, int trial) {
  const std::uint64_t seed = stats::DeriveSeed(campaign_seed, static_cast<std::uint64_t>(trial));
  const auto twin = sim::LoadLayoutScene(sim::RandomLayout(seed, cfg.model), "trial " + std::to_string(trial));
  TrialSetup setup = base;
  setup.trial = trial;
  setup.error_seed = stats::DeriveSeed(seed, 1);
  const TrialOutcome o = RunTrial(*twin, setup);
  int first = 0, first_ok = 0;
  std::vector<std::string> seen;
  for (const sim::RouteRow& r : o.rows) {
    if (r.route.step != control::Step::kPick || std::find(seen.begin(), seen.end(), r.object_name) != seen.end()) continue;
    seen.push_back(r.object_name);
    ++first;
    first_ok += r.success ? 1 : 0;
  }
  char line[384];
  const auto& off = o.errors.joint_offset_deg;
  std::snprintf(line, sizeof line, "%d,%llu,%d,%d,%d,%d,%d,%d,%zu,%.3f,%.3f,%d,%llu,%.1f,%.4f,%.4f,%.4f\n", trial,
                static_cast<unsigned long long>(seed), o.summary.objects, o.summary.picked, o.summary.placed, first,
                first_ok, o.summary.skipped, o.rows.size(), o.sim_s, o.wall_s, o.warnings,
                static_cast<unsigned long long>(o.errors.seed), o.errors.lux, off[0], off[1], off[2]);
  std::string text = line;
  for (const sim::RouteRow& r : o.rows) text += sim::RoutesCsvLine(r);
  return text;
}

// Worker j of J runs trials i ≡ j (mod J) from `first`, each into its own
// partial file (written whole, then renamed: a killed worker leaves none).
[[noreturn]] void Worker(const config::ArmConfig& cfg, const TrialSetup& setup, const McArgs& a, int first, int j) {
  // One rendering thread per worker (llvmpipe would start one per core in
  // each), so that J workers do not oversubscribe the cores. A user's own
  // setting wins.
  if (a.jobs > 1) setenv("LP_NUM_THREADS", "1", 0);
  try {
    for (int i = first; i < a.trials; ++i) {
      if ((i - first) % a.jobs != j || fs::exists(PartialPath(a.out, i))) continue;
      const std::string text = RunOneTrial(cfg, setup, a.seed, i);
      const std::string tmp = PartialPath(a.out, i) + ".tmp";
      std::ofstream(tmp) << text;
      fs::rename(tmp, PartialPath(a.out, i));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mearm montecarlo: worker %d: %s\n", j, e.what());
    std::fflush(stderr);
    _exit(kExitUsage);
  }
  std::fflush(stderr);
  _exit(kExitOk);
}

int CountLines(const std::string& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

// Keeps the routes of trials below `done` (a campaign killed between writing
// a trial's routes and its trials.csv line left some of the next one).
void TruncateRoutes(const std::string& path, int done) {
  std::ifstream in(path);
  std::string header, line, kept;
  std::getline(in, header);
  while (std::getline(in, line)) {
    if (!line.empty() && std::stoi(line.substr(0, line.find(','))) < done) kept += line + "\n";
  }
  in.close();
  std::ofstream(path) << header << "\n" << kept;
}

void PrintProgress(int done, int total, int resumed_from, double elapsed_s) {
  const int width = 30;
  const int filled = total ? width * done / total : width;
  const int ran = done - resumed_from;
  const double eta_s = ran > 0 ? elapsed_s / ran * (total - done) : 0.0;
  std::fprintf(stderr, "\r[%s%s] %d/%d trials  %.0f s  ETA %.0f s ", std::string(filled, '#').c_str(),
               std::string(width - filled, '.').c_str(), done, total, elapsed_s, eta_s);
  if (done == total || !isatty(2)) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

std::string ReadText(const std::string& path);

int RunMonteCarlo(const GlobalOptions& global, const McArgs& a) {
  if (a.trials < 1) throw UsageError("montecarlo: --trials must be at least 1");
  if (a.jobs < 1 || a.jobs > 64) throw UsageError("montecarlo: --jobs must be in 1..64");
  const config::ArmConfig cfg = global.LoadConfig();
  TrialSetup setup;
  setup.arm = &cfg;
  const std::string errors_file = a.errors_file.empty() ? config::ShippedErrorConfigPath() : a.errors_file;
  setup.errors = config::LoadErrorProfile(errors_file, a.profile);
  setup.servos = config::LoadServoProfile(config::ShippedServoConfigPath(), setup.errors.servo_profile);
  setup.profile = config::ResolveDetectionProfile("default");

  const std::string trials_path = a.out + "/trials.csv", routes_path = a.out + "/routes.csv";
  const std::string campaign_path = a.out + "/campaign.json";
  const Json campaign = {{"seed", a.seed}, {"profile", a.profile}, {"errors_file", errors_file}};
  int done = 0;
  if (fs::exists(trials_path)) {
    if (!a.resume) {
      throw UsageError("montecarlo: " + a.out + " already holds a campaign: add --resume to finish it, or pick another --out");
    }
    std::ifstream in(campaign_path);
    Json before;
    try {
      before = Json::parse(in);
    } catch (const std::exception&) {
      throw UsageError("montecarlo: " + campaign_path + ": missing or unreadable: cannot resume");
    }
    if (before["seed"] != a.seed || before["profile"] != a.profile || before.value("errors_file", "") != errors_file) {
      throw UsageError("montecarlo: --resume with --seed " + std::to_string(a.seed) + " --profile " + a.profile +
                       " --errors-file " + errors_file + ", but " + a.out + " was started with " + before.dump() +
                       ": give the same seed, profile and errors file");
    }
    done = std::max(0, CountLines(trials_path) - 1);
    TruncateRoutes(routes_path, done);
  } else {
    std::error_code ec;
    fs::create_directories(a.out, ec);
    std::ofstream t(trials_path), r(routes_path);
    if (!t || !r) throw UsageError("montecarlo: --out " + a.out + ": cannot write there");
    t << TrialsCsvHeader();
    r << sim::RoutesCsvHeader();
    std::ofstream(campaign_path) << campaign.dump(2) << "\n";
  }
  fs::create_directories(a.out + "/.partial");
  const int resumed_from = done;
  std::cerr << "mearm montecarlo: " << a.trials << " trials, seed " << a.seed << ", profile " << a.profile << ", "
            << a.jobs << (a.jobs == 1 ? " job" : " jobs") << (done ? ", resuming at trial " + std::to_string(done) : "")
            << "\n";

  // The workers start before this process touches MuJoCo or GL.
  std::cout.flush();
  std::vector<pid_t> workers;
  for (int j = 0; j < a.jobs && done < a.trials; ++j) {
    const pid_t pid = fork();
    if (pid < 0) throw UsageError("montecarlo: cannot start a worker process");
    if (pid == 0) Worker(cfg, setup, a, done, j);
    workers.push_back(pid);
  }
  // Merge the finished trials in order, so the files are the same whatever --jobs.
  const auto t0 = std::chrono::steady_clock::now();
  std::ofstream trials_out(trials_path, std::ios::app), routes_out(routes_path, std::ios::app);
  int failed_worker = 0;
  while (done < a.trials) {
    const std::string partial = PartialPath(a.out, done);
    if (fs::exists(partial)) {
      std::ifstream in(partial);
      std::string trial_line, rest, line;
      std::getline(in, trial_line);
      while (std::getline(in, line)) rest += line + "\n";
      in.close();
      routes_out << rest << std::flush;  // routes first: a kill here is undone on --resume
      trials_out << trial_line << "\n" << std::flush;
      fs::remove(partial);
      ++done;
      PrintProgress(done, a.trials, resumed_from,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      continue;
    }
    int status = 0;
    const pid_t exited = waitpid(-1, &status, WNOHANG);
    if (exited > 0 && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
      failed_worker = WIFEXITED(status) ? WEXITSTATUS(status) : kExitFailed;
      break;
    }
    if (exited < 0 && !fs::exists(partial)) {  // every worker is gone and the trial never came
      failed_worker = kExitFailed;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (pid_t pid : workers) {
    if (failed_worker) kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
  }
  if (failed_worker) {
    std::cerr << "mearm montecarlo: stopped at trial " << done << " of " << a.trials
              << "; the finished trials are kept: run again with --resume\n";
    return failed_worker;
  }
  trials_out.close();
  routes_out.close();
  fs::remove_all(a.out + "/.partial");
  const std::string incomplete = WriteReport(a.out, cfg);
  if (a.json) std::cout << ReadText(a.out + "/summary.json");
  std::cerr << "results: " << routes_path << ", " << trials_path << ", " << a.out << "/summary.json, " << a.out
            << "/report.html\n";
  if (incomplete.empty()) return kExitOk;
  std::cerr << "mearm montecarlo: " << incomplete << "\n";
  return kExitFailed;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void RegisterMonteCarloCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<McArgs>();
  CLI::App* mc = app.add_subcommand("montecarlo", "Run seeded random sorting trials and their error statistics "
                                                  "(the paper's Tables 8 and 9, the Weibull fit)");
  mc->add_option("--trials", a->trials, "Number of trials (default 100)");
  mc->add_option("--seed", a->seed, "Campaign seed: trial i draws from its own stream of it (recorded)");
  mc->add_option("--jobs", a->jobs, "Worker processes (default 1); the results do not depend on it");
  mc->add_option("--profile", a->profile,
                 "Error-model profile: paper (default, calibrated to the paper's hardware) or nominal (no errors)");
  mc->add_option("--errors-file", a->errors_file, "Error-model file (default models/mearm/errors.yaml)");
  mc->add_option("--out", a->out, "Folder for routes.csv, trials.csv, summary.json (default montecarlo_out)");
  mc->add_flag("--resume", a->resume, "Finish a campaign in --out that was stopped");
  mc->add_flag("--json", a->json, "Print summary.json on stdout");
  mc->callback([a, &global, selected] { *selected = [a, &global] { return RunMonteCarlo(global, *a); }; });

  auto dir = std::make_shared<std::string>();
  CLI::App* report = app.add_subcommand("report", "Rebuild a campaign's summary.json, plots and report.html from its CSVs");
  report->add_option("dir", *dir, "The montecarlo --out folder")->required();
  report->callback([dir, &global, selected] {
    *selected = [dir, &global] {
      const std::string incomplete = WriteReport(*dir, global.LoadConfig());
      std::cerr << "report: " << *dir << "/report.html\n";
      if (incomplete.empty()) return kExitOk;
      std::cerr << "mearm report: " << incomplete << "\n";
      return kExitFailed;
    };
  });
}

}  // namespace mearm::app
