#include "trial/campaign.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/paths.h"
#include "trial/model_files.h"
#include "stats/seeding.h"
#include "trial/outputs.h"
#include "trial/report.h"
#include "trial/run_trial.h"
#include "trial/summary.h"

namespace mearm::trial {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// A worker's exit codes.
constexpr int kWorkerOk = 0, kWorkerBadInput = 2;

std::string PartialPath(const std::string& dir, int trial) {
  char name[64];
  std::snprintf(name, sizeof name, "/.partial/trial_%06d.csv", trial);
  return dir + name;
}

// Trial i's inputs: the campaign's, with the trial's seed and number.
TrialInputs TrialOf(const TrialInputs& base, std::uint64_t campaign_seed, int trial) {
  TrialInputs in = base;
  in.config.seed = stats::DeriveSeed(campaign_seed, static_cast<std::uint64_t>(trial));
  in.config.trial = trial;
  return in;
}

// One trial: its trials.csv line, then its routes.csv lines.
std::string RunOneTrial(const TrialInputs& base, std::uint64_t campaign_seed, int trial) {
  const TrialInputs in = TrialOf(base, campaign_seed, trial);
  const TrialResult r = RunTrial(in);
  int first = 0, first_ok = 0;
  std::vector<std::string> seen;
  for (const RouteRecord& rec : r.routes) {
    if (!rec.is_pick() || std::find(seen.begin(), seen.end(), rec.object_name) != seen.end()) continue;
    seen.push_back(rec.object_name);
    ++first;
    first_ok += rec.success.value_or(false) ? 1 : 0;
  }
  char line[384];
  const auto& off = r.errors.joint_offset_deg;
  std::snprintf(line, sizeof line, "%d,%llu,%d,%d,%d,%d,%d,%d,%zu,%.3f,%.3f,%d,%llu,%.1f,%.4f,%.4f,%.4f\n", trial,
                static_cast<unsigned long long>(in.config.seed), r.twin.objects, r.twin.picked, r.twin.placed, first,
                first_ok, r.twin.skipped, r.routes.size(), r.sim_s, r.wall_s, r.warnings,
                static_cast<unsigned long long>(r.errors.seed), r.errors.lux, off[0], off[1], off[2]);
  std::string text = line;
  for (const RouteRecord& rec : r.routes) text += RoutesCsvLine(rec, Backend::kSim);
  return text;
}

// Worker j of J runs trials i ≡ j (mod J) from `first`, each into its own
// partial file (written whole, then renamed: a killed worker leaves none).
[[noreturn]] void Worker(const TrialInputs& base, const CampaignConfig& c, int first, int j) {
  // One rendering thread per worker (llvmpipe would start one per core in
  // each), so that J workers do not oversubscribe the cores. A user's own
  // setting wins.
  if (c.jobs > 1) setenv("LP_NUM_THREADS", "1", 0);
  try {
    for (int i = first; i < c.trials; ++i) {
      if ((i - first) % c.jobs != j || fs::exists(PartialPath(c.out, i))) continue;
      const std::string text = RunOneTrial(base, c.seed, i);
      const std::string tmp = PartialPath(c.out, i) + ".tmp";
      std::ofstream(tmp) << text;
      fs::rename(tmp, PartialPath(c.out, i));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mearm montecarlo: worker %d: %s\n", j, e.what());
    std::fflush(stderr);
    _exit(kWorkerBadInput);
  }
  std::fflush(stderr);
  _exit(kWorkerOk);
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

TrialInputs CampaignInputs(const CampaignConfig& c) {
  TrialConfig t;
  t.scene = "random";
  t.errors = c.profile;
  t.errors_file = c.errors_file;
  t.arm_config = c.arm_config;
  return LoadTrialInputs(t);
}

std::string ErrorsFile(const CampaignConfig& c) {
  return c.errors_file.empty() ? config::ShippedErrorConfigPath() : c.errors_file;
}

// Starts the files, or checks that `out` holds this campaign; returns the trials done.
int OpenCampaign(const CampaignConfig& c) {
  const std::string trials_path = c.out + "/trials.csv", routes_path = c.out + "/routes.csv";
  const std::string campaign_path = c.out + "/campaign.json";
  const Json campaign = {{"seed", c.seed}, {"profile", c.profile}, {"errors_file", ErrorsFile(c)}};
  if (!fs::exists(trials_path)) {
    std::error_code ec;
    fs::create_directories(c.out, ec);
    std::ofstream t(trials_path), r(routes_path);
    if (!t || !r) throw TrialError("montecarlo: --out " + c.out + ": cannot write there");
    t << TrialsCsvHeader();
    r << RoutesCsvHeader(Backend::kSim);
    std::ofstream(campaign_path) << campaign.dump(2) << "\n";
    return 0;
  }
  if (!c.resume) {
    throw TrialError("montecarlo: " + c.out + " already holds a campaign: add --resume to finish it, or pick another --out");
  }
  std::ifstream in(campaign_path);
  Json before;
  try {
    before = Json::parse(in);
  } catch (const std::exception&) {
    throw TrialError("montecarlo: " + campaign_path + ": missing or unreadable: cannot resume");
  }
  if (before["seed"] != c.seed || before["profile"] != c.profile || before.value("errors_file", "") != ErrorsFile(c)) {
    throw TrialError("montecarlo: --resume with --seed " + std::to_string(c.seed) + " --profile " + c.profile +
                     " --errors-file " + ErrorsFile(c) + ", but " + c.out + " was started with " + before.dump() +
                     ": give the same seed, profile and errors file");
  }
  const int done = std::max(0, CountLines(trials_path) - 1);
  TruncateRoutes(routes_path, done);
  return done;
}

// Appends trial `done`'s partial file to the campaign's files.
void MergeTrial(const std::string& partial, std::ofstream* trials_out, std::ofstream* routes_out) {
  std::ifstream in(partial);
  std::string trial_line, rest, line;
  std::getline(in, trial_line);
  while (std::getline(in, line)) rest += line + "\n";
  in.close();
  *routes_out << rest << std::flush;  // routes first: a kill here is undone on --resume
  *trials_out << trial_line << "\n" << std::flush;
  fs::remove(partial);
}

// Merges the finished trials in order, so the files are the same whatever
// the jobs; returns the first failed worker's exit code (0: none).
int MergeInOrder(const CampaignConfig& c, int done, int resumed_from, const CampaignProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  std::ofstream trials_out(c.out + "/trials.csv", std::ios::app), routes_out(c.out + "/routes.csv", std::ios::app);
  while (done < c.trials) {
    const std::string partial = PartialPath(c.out, done);
    if (fs::exists(partial)) {
      MergeTrial(partial, &trials_out, &routes_out);
      ++done;
      if (progress) {
        progress(done, c.trials, resumed_from,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      continue;
    }
    int status = 0;
    const pid_t exited = waitpid(-1, &status, WNOHANG);
    if (exited > 0 && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
    }
    if (exited < 0 && !fs::exists(partial)) return 1;  // every worker is gone and the trial never came
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

}  // namespace

void CampaignConfig::Validate() const {
  if (trials < 1) throw std::invalid_argument("--trials must be at least 1");
  if (jobs < 1 || jobs > 64) throw std::invalid_argument("--jobs must be in 1..64");
}

CampaignOutcome RunCampaign(const CampaignConfig& c, const CampaignProgress& progress) {
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw TrialError("montecarlo: " + std::string(e.what()));
  }
  const TrialInputs base = CampaignInputs(c);
  CampaignOutcome outcome;
  int done = outcome.resumed_from = OpenCampaign(c);
  fs::create_directories(c.out + "/.partial");
  if (progress) progress(done, c.trials, done, 0.0);
  // The workers start before this process touches MuJoCo or GL.
  std::fflush(stdout);
  std::vector<pid_t> workers;
  for (int j = 0; j < c.jobs && done < c.trials; ++j) {
    const pid_t pid = fork();
    if (pid < 0) throw TrialError("montecarlo: cannot start a worker process");
    if (pid == 0) Worker(base, c, done, j);
    workers.push_back(pid);
  }
  const int failed = MergeInOrder(c, done, outcome.resumed_from, progress);
  for (pid_t pid : workers) {
    if (failed) kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
  }
  if (failed) {
    throw CampaignStopped("montecarlo: stopped after " + std::to_string(CountLines(c.out + "/trials.csv") - 1) +
                              " of " + std::to_string(c.trials) + " trials; the finished trials are kept: run again with --resume",
                          failed);
  }
  fs::remove_all(c.out + "/.partial");
  outcome.report_incomplete = WriteReport(c.out, base.arm);
  return outcome;
}

}  // namespace mearm::trial
