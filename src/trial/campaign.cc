#include "trial/campaign.h"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "core/json.h"

#include "config/paths.h"
#include "io/atomic_file.h"
#include "io/journal.h"
#include "io/output_dir.h"
#include "stats/seeding.h"
#include "trial/campaign_files.h"
#include "trial/outputs.h"
#include "trial/report.h"
#include "trial/run_trial.h"
#include "trial/summary.h"
#include "trial/workers.h"

namespace mearm::trial {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

// The arms' seeds: a stream apart from every trial's DeriveSeed(seed, i).
constexpr std::uint64_t kArmStream = 1ull << 43;

// A worker's exit codes.
constexpr int kWorkerOk = 0, kWorkerFailed = 1, kWorkerBadInput = 2;

// The campaign folder's files. Rows go to the journals (NAME.partial) while
// it runs; they are renamed over trials.csv, routes.csv, timing.csv and
// campaign.json when every trial is in.
struct Files {
  explicit Files(const std::string& d)
      : trials(d + "/trials.csv"), routes(d + "/routes.csv"), timing(d + "/timing.csv"),
        campaign(d + "/campaign.json"), workers(d + "/.workers") {}
  std::string trials, routes, timing, campaign, workers;
  std::string WorkerFile(int trial) const {
    char name[32];
    std::snprintf(name, sizeof name, "/trial_%06d.csv", trial);
    return workers + name;
  }
};

struct Journals {
  std::unique_ptr<io::Journal> trials, routes, timing;
};

// Trial i's inputs: the campaign's, with the trial's seed, number and arm.
TrialInputs TrialOf(const TrialInputs& base, const CampaignConfig& c, int trial) {
  TrialInputs in = base;
  in.config.seed = stats::DeriveSeed(c.seed, static_cast<std::uint64_t>(trial));
  in.config.trial = trial;
  in.arm_index = c.ArmOf(trial);
  if (c.arms > 0) {
    in.config.arm_seed = ArmSeed(c.seed, in.arm_index);
    in.arm_errors = sim::DrawArm(base.errors, in.config.arm_seed);
  }
  return in;
}

// One trial: its trials.csv line, its timing.csv line, then its routes.csv lines.
std::string RunOneTrial(const TrialInputs& base, const CampaignConfig& c, int trial) {
  const TrialInputs in = TrialOf(base, c, trial);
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
  std::snprintf(line, sizeof line, "%d,%llu,%d,%d,%d,%d,%d,%d,%zu,%.3f,%d,%llu,%.1f,%.4f,%.4f,%.4f,%d\n%d,%.3f\n", trial,
                static_cast<unsigned long long>(in.config.seed), r.twin.objects, r.twin.picked, r.twin.placed, first,
                first_ok, r.twin.skipped, r.routes.size(), r.sim_s, r.warnings,
                static_cast<unsigned long long>(r.errors.seed), r.errors.lux, off[0], off[1], off[2], r.errors.arm_index,
                trial, r.wall_s);
  std::string text = line;
  for (const RouteRecord& rec : r.routes) text += RoutesCsvLine(rec, Backend::kSim);
  return text;
}

// Which trials a worker runs: i = first + offset, first + offset + stride, ...
struct Share {
  int first = 0, stride = 1, offset = 0;
};

// A worker runs its share of the trials, each into its own file (written
// whole, then renamed: a killed worker leaves none). It dies with the
// campaign's process.
[[noreturn]] void Worker(const TrialInputs& base, const CampaignConfig& c, const Files& files, Share share) {
  // One rendering thread per worker (llvmpipe would start one per core in
  // each), so that the workers do not oversubscribe the cores. A user's own
  // setting wins.
  if (share.stride > 1) setenv("LP_NUM_THREADS", "1", 0);
  try {
    for (int i = share.first + share.offset; i < c.End(); i += share.stride) {
      if (fs::exists(files.WorkerFile(i))) continue;
      io::WriteFileAtomically(files.WorkerFile(i), RunOneTrial(base, c, i));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mearm montecarlo: worker %d: %s\n", share.offset, e.what());
    std::fflush(stderr);
    _exit(dynamic_cast<const io::WriteError*>(&e) ? kWorkerFailed : kWorkerBadInput);
  }
  std::fflush(stderr);
  _exit(kWorkerOk);
}

pid_t StartWorker(const TrialInputs& base, const CampaignConfig& c, const Files& files, Share share, int lock_fd) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw TrialError("montecarlo: cannot start a worker process");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(kWorkerBadInput);  // the campaign died before the line above
    close(lock_fd);
    Worker(base, c, files, share);
  }
  return pid;
}

}  // namespace

TrialInputs LoadCampaignInputs(const CampaignConfig& c) {
  TrialConfig t;
  t.scene = "random";
  t.area = c.area;
  t.per_color = c.per_color;
  t.errors = c.profile;
  t.errors_file = c.errors_file;
  t.arm_config = c.arm_config;
  t.servo_file = c.servo_file;
  t.detection = c.detection;
  t.camera_mount = c.camera_mount;
  t.backend = c.backend;
  t.firmware = c.firmware;
  return LoadTrialInputs(t);
}

namespace {

std::string OrShipped(const std::string& path, const std::string& shipped) { return path.empty() ? shipped : path; }

// What the campaign is, with every file it reads fingerprinted by content.
Json CampaignJson(const CampaignConfig& c) {
  const std::string errors = OrShipped(c.errors_file, config::ShippedErrorConfigPath());
  const std::string servos = OrShipped(c.servo_file, config::ShippedServoConfigPath());
  const Json files = {
      {"errors", Fingerprint(ReadFileBytes(errors, "montecarlo: --errors-file"))},
      {"arm", c.arm_config.empty() ? std::string("built-in") : Fingerprint(ReadFileBytes(c.arm_config, "--config"))},
      {"servos", Fingerprint(ReadFileBytes(servos, "montecarlo: servo model"))}};
  Json files_read = files;
  if (!vision::BuiltInProfile(c.detection)) files_read["detection"] = Fingerprint(ReadFileBytes(c.detection, "montecarlo: --detection"));
  if (!c.camera_mount.empty()) files_read["camera_mount"] = Fingerprint(ReadFileBytes(c.camera_mount, "montecarlo: --camera-mount"));
  if (c.backend == Backend::kHil) files_read["firmware"] = Fingerprint(ReadFileBytes(FirmwareElf(c.firmware), "montecarlo: --firmware"));
  Json j = {{"seed", c.seed}, {"profile", c.profile}, {"arms", c.arms}, {"area", c.area}, {"backend", ToString(c.backend)}, {"errors_file", errors},
            {"detection", c.detection}, {"arm_config", c.arm_config.empty() ? std::string("built-in") : c.arm_config}, {"fingerprints", files_read}};
  if (c.per_color != 4) j["per_color"] = c.per_color;  // campaigns of the paper's 12 read as before
  if (c.IsSlice()) j["slice"] = {{"trials", c.trials}, {"first", c.First()}, {"end", c.End()}};
  return j;
}

// "A:B of N", or "none" (the whole campaign).
std::string SliceText(const Json& campaign) {
  const Json s = campaign.value("slice", Json());
  if (!s.is_object()) return "none";
  return s.value("first", Json()).dump() + ":" + s.value("end", Json()).dump() + " of " + s.value("trials", Json()).dump();
}

// A campaign.json key's value where the file has none: a campaign from
// before the admitted area drew from the paper's box; one from before
// backends ran on the twin's servo model; one from before --detection saw
// with the default profile; one from before --arms ran on the profile's arm;
// one without per_color drew the paper's 12 (4 of each colour).
Json CampaignKey(const Json& campaign, const std::string& key) {
  return campaign.value(key, key == "area"        ? Json("paper")
                             : key == "backend"   ? Json("sim")
                             : key == "detection" ? Json("default")
                             : key == "arms"      ? Json(0)
                             : key == "per_color" ? Json(4)
                                                  : Json());
}

// Refuses a resume whose configuration differs from the one the campaign began with.
void CheckSameCampaign(const Json& before, const Json& now, const std::string& path) {
  for (const std::string key : {"seed", "profile", "arms", "area", "per_color", "backend", "detection", "slice"}) {
    const Json began = CampaignKey(before, key);
    if (key == "slice") {
      if (began != now.value(key, Json())) {
        throw TrialError("montecarlo: --resume with --trials-range " + SliceText(now) + ", but " + path +
                         " began with " + SliceText(before) + ": give the same --trials and --trials-range");
      }
      continue;
    }
    const Json given = CampaignKey(now, key);
    if (began != given) {
      std::string flag = key;
      std::replace(flag.begin(), flag.end(), '_', '-');
      throw TrialError("montecarlo: --resume with " + key + " " + given.dump() + ", but " + path + " began with " +
                       began.dump() + ": give the same --" + flag);
    }
  }
  const Json was = before.value("fingerprints", Json::object());
  for (const auto& [name, print] : now["fingerprints"].items()) {
    if (was.value(name, Json()) != print) {
      throw TrialError("montecarlo: --resume: the " + name + " file's content is not what " + path +
                       " began with (fingerprint " + was.value(name, Json("none")).dump() + ", now " + print.dump() +
                       "): restore it, or start a new campaign in another --out");
    }
  }
}

Json ReadCampaignJson(const std::string& path) {
  try {
    return Json::parse(ReadFileBytes(path, "montecarlo:"));
  } catch (const nlohmann::json::exception&) {
    throw TrialError("montecarlo: " + path + ": not the JSON a campaign writes: cannot resume; start again in another --out");
  }
}

std::string Journalled(const std::string& path) {
  return fs::exists(io::PartialPath(path)) ? io::PartialPath(path) : path;
}

// The journals of a new campaign: its configuration first, so that a kill
// at any moment leaves no trials journal without the campaign.json that
// --resume checks it against (a kill between them resumed as "missing").
int StartCampaign(const Files& f, const Json& campaign, Journals* j) {
  fs::remove_all(f.workers);
  io::WriteFileAtomically(io::PartialPath(f.campaign), campaign.dump(2) + "\n");
  j->routes = std::make_unique<io::Journal>(f.routes, RoutesCsvHeader(Backend::kSim));
  j->timing = std::make_unique<io::Journal>(f.timing, "trial,wall_s\n");
  j->trials = std::make_unique<io::Journal>(f.trials, TrialsCsvHeader());
  return 0;
}

// The journals of a stopped campaign, holding the trials it keeps.
int ResumeCampaign(const CampaignConfig& c, const Files& f, const Json& campaign, Journals* j,
                   std::vector<std::string>* notes) {
  const std::string json_path = Journalled(f.campaign);
  if (!fs::exists(json_path) && fs::exists(Journalled(f.trials))) {
    throw TrialError("montecarlo: --resume: " + f.campaign + " is missing, so the configuration of the trials in " +
                     Journalled(f.trials) + " cannot be checked: restore it, or start again in another --out");
  }
  if (!fs::exists(json_path) || !fs::exists(Journalled(f.trials))) {  // killed before it wrote anything
    notes->push_back("nothing was there to resume: the campaign starts at trial " + std::to_string(c.First()));
    return StartCampaign(f, campaign, j);
  }
  CheckSameCampaign(ReadCampaignJson(json_path), campaign, json_path);
  const KeptRows kept = KeepAgreeingRows(Journalled(f.trials), Journalled(f.routes), Journalled(f.timing), c.First());
  *notes = kept.notes;
  j->routes = std::make_unique<io::Journal>(f.routes, RoutesCsvHeader(Backend::kSim) + kept.routes_rows);
  j->timing = std::make_unique<io::Journal>(f.timing, "trial,wall_s\n" + kept.timing_rows);
  j->trials = std::make_unique<io::Journal>(f.trials, TrialsCsvHeader() + kept.trials_rows);
  io::WriteFileAtomically(io::PartialPath(f.campaign), campaign.dump(2) + "\n");
  return kept.trials;
}

// Appends a worker's trial to the journals: its routes first, its trials.csv
// line last (a kill between them is undone on --resume).
void MergeTrial(const std::string& worker_file, Journals* j) {
  const std::vector<std::string> lines = io::ReadWholeLines(worker_file).lines;
  if (lines.size() < 2) throw TrialError(worker_file + ": a worker's trial file without its rows");
  std::string routes;
  for (std::size_t k = 2; k < lines.size(); ++k) routes += lines[k] + "\n";
  j->routes->Append(routes);
  j->timing->Append(lines[1] + "\n");
  j->trials->Append(lines[0] + "\n");
  fs::remove(worker_file);
}

// Puts a trial another rank sent beside the workers' files, so that it is
// on disk at once (and merged in its turn, or kept for --resume).
// A resumed campaign merges the trials a stopped run had received but not
// merged (kept here) while the ranks, dealt trials from the resume point,
// run them again: one already merged that arrives again is that trial,
// seeded alike, and is dropped.
void KeepRankTrial(const RankTrial& t, const CampaignConfig& c, const Files& f, int done, CampaignRanks* ranks) {
  if (t.trial >= c.First() && t.trial < done && c.resume) return;
  if (t.trial < done || t.trial >= c.End()) {
    ranks->Abort("mearm montecarlo: rank 0 received trial " + std::to_string(t.trial) + ", which is not among trials " +
                     std::to_string(done) + ".." + std::to_string(c.End() - 1) + " still to merge: stopped",
                 1);
  }
  io::WriteFileAtomically(f.WorkerFile(t.trial), t.rows);
}

// Merges the finished trials in order, so the files are the same whatever
// the jobs and ranks; returns the first failed worker's exit code (0: none).
int MergeInOrder(const CampaignConfig& c, const Files& f, int done, int resumed_from, Journals* j,
                 const CampaignProgress& progress, CampaignRanks* ranks, const std::function<bool()>& run_own_next) {
  const auto t0 = std::chrono::steady_clock::now();
  while (done < c.End()) {
    if (ranks) {
      while (const std::optional<RankTrial> t = ranks->TryReceive()) KeepRankTrial(*t, c, f, done, ranks);
    }
    const std::string file = f.WorkerFile(done);
    if (fs::exists(file)) {
      MergeTrial(file, j);
      ++done;
      if (progress) {
        progress(done - c.First(), c.End() - c.First(), resumed_from,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      continue;
    }
    if (run_own_next && run_own_next()) continue;  // rank 0's own next trial, while the others' come in
    int status = 0;
    const pid_t exited = waitpid(-1, &status, WNOHANG);
    if (exited > 0 && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
    }
    // Every worker is gone and the trial never came (nor can it, from a rank).
    if (exited < 0 && !ranks && !fs::exists(file)) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(ranks ? 5 : 20));
  }
  return 0;
}

// A rank other than 0: its share of the trials, each sent to rank 0.
CampaignOutcome RunRankShare(const CampaignConfig& c, const JoinRanks& join, CampaignRanks* joined) {
  const TrialInputs base = LoadCampaignInputs(c);
  setenv("LP_NUM_THREADS", "1", 0);  // one rank a core (see Worker)
  std::unique_ptr<CampaignRanks> owned;
  CampaignRanks* ranks = joined;
  if (!ranks) ranks = (owned = join()).get();
  CampaignOutcome outcome;
  outcome.rank_share_only = true;
  const long long first = ranks->Broadcast(0);
  if (first < 0) {
    outcome.stopped_by_rank0 = true;
    return outcome;
  }
  for (long long i = first + c.rank; i < c.End(); i += c.ranks) {
    RankTrial t{.trial = static_cast<int>(i), .rows = {}};
    try {
      t.rows = RunOneTrial(base, c, t.trial);
    } catch (const std::exception& e) {
      ranks->Abort("mearm montecarlo: rank " + std::to_string(c.rank) + ", trial " + std::to_string(i) + ": " + e.what(),
                   kWorkerBadInput);
    }
    ranks->SendTrial(t);
  }
  return outcome;
}

// Every trial is in: the journals become the campaign's files.
void CommitCampaign(const Files& f, Journals* j) {
  j->routes->Commit();
  j->timing->Commit();
  j->trials->Commit();
  io::detail::RenameOver(io::PartialPath(f.campaign), f.campaign);
  fs::remove_all(f.workers);
}

}  // namespace

std::uint64_t ArmSeed(std::uint64_t seed, int arm) {
  return stats::DeriveSeed(stats::DeriveSeed(seed, kArmStream), static_cast<std::uint64_t>(arm));
}

std::string ArmsCsv(const CampaignConfig& c, const sim::ErrorModel& errors) {
  std::string text =
      "arm,drawn,seed,offset_base_deg,offset_shoulder_deg,offset_elbow_deg,offset_gripper_pitch_deg,offset_gripper_deg,"
      "link_d1_cm,link_a1_cm,link_a2_cm,link_a3_cm,link_a4_cm,camera_dx_cm,camera_dy_cm,camera_dz_cm,camera_rx_deg,"
      "camera_ry_deg,camera_rz_deg,camera_focal_pct,camera_du_px,camera_dv_px\n";
  for (int k = 0; k < std::max(c.arms, 1); ++k) {
    const std::uint64_t seed = c.arms > 0 ? ArmSeed(c.seed, k) : 0;
    const sim::ArmErrors a = c.arms > 0 ? sim::DrawArm(errors, seed) : errors.arm;
    text += std::to_string(k) + "," + (c.arms > 0 ? "1," : "0,") + std::to_string(seed);
    auto cells = [&](const double* v, std::size_t n) {
      for (std::size_t i = 0; i < n; ++i) {
        char cell[32];
        std::snprintf(cell, sizeof cell, ",%.6f", v[i]);
        text += cell;
      }
    };
    cells(a.joint_offset_deg.data(), a.joint_offset_deg.size());
    cells(a.link_delta_cm.data(), a.link_delta_cm.size());
    cells(a.camera_offset_cm.data(), 3);
    cells(a.camera_rotation_deg.data(), 3);
    cells(&a.camera_focal_pct, 1);
    cells(a.camera_principal_offset_px.data(), 2);
    text += "\n";
  }
  return text;
}

std::vector<std::string> CampaignOutputNames() {
  return {"trials.csv", "routes.csv", "timing.csv", "campaign.json", "arms.csv", ".workers", "inputs",
          "summary.json", "plots", "report.html"};
}

void CampaignConfig::Validate() const {
  if (trials < 1 || trials > kMaxTrials) {
    throw std::invalid_argument("--trials " + std::to_string(trials) + " must be in 1.." + std::to_string(kMaxTrials));
  }
  if (arms < 0 || arms > kMaxArms) {
    throw std::invalid_argument("--arms " + std::to_string(arms) + " must be in 0.." + std::to_string(kMaxArms));
  }
  if (arms > 0 && trials % arms != 0) {
    throw std::invalid_argument("--arms " + std::to_string(arms) + ": the campaign's " + std::to_string(trials) +
                                " trials do not split evenly over the arms");
  }
  if (jobs < 1 || jobs > 64) throw std::invalid_argument("--jobs " + std::to_string(jobs) + " must be in 1..64");
  if (ranks < 1 || ranks > kMaxRanks || rank < 0 || rank >= ranks) {
    throw std::invalid_argument("rank " + std::to_string(rank) + " of " + std::to_string(ranks) +
                                ": the MPI job's place must be a rank in 0.." + std::to_string(kMaxRanks - 1));
  }
  if (range_end != 0 && (range_first < 0 || range_first >= range_end || range_end > trials)) {
    throw std::invalid_argument("--trials-range " + std::to_string(range_first) + ":" + std::to_string(range_end) +
                                " must be A:B with 0 <= A < B <= --trials " + std::to_string(trials));
  }
  if (ranks > 1 && jobs > 1) {
    throw std::invalid_argument("--jobs " + std::to_string(jobs) + " under mpirun with " + std::to_string(ranks) +
                                " ranks: give one rank a core (mpirun -n) and no --jobs");
  }
  if (area != "admitted" && area != "paper") throw std::invalid_argument("--area '" + area + "' must be admitted or paper");
  if (per_color < 1 || per_color > kMaxPerColor) {
    throw std::invalid_argument("--per-color " + std::to_string(per_color) + " must be 1.." + std::to_string(kMaxPerColor) +
                                " objects of each colour");
  }
  if (backend == Backend::kSerial) {
    throw std::invalid_argument("--backend serial: a campaign runs on the twin: sim (the servo model) or hil (the firmware in simavr)");
  }
  if (backend != Backend::kHil && !firmware.empty()) {
    throw std::invalid_argument("--firmware " + firmware + " goes with --backend hil only");
  }
}

CampaignOutcome RunCampaign(const CampaignConfig& c, const CampaignProgress& progress, const JoinRanks& join,
                            CampaignRanks* joined) {
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw TrialError("montecarlo: " + std::string(e.what()));
  }
  if (c.ranks > 1 && !join && !joined) {
    throw TrialError("montecarlo: " + std::to_string(c.ranks) + " ranks, but no MPI to join them");
  }
  if (c.rank > 0) return RunRankShare(c, join, joined);
  // Rank 0 of several: a refusal before the trials start stops the other ranks too.
  std::unique_ptr<CampaignRanks> owned;
  CampaignRanks* ranks = nullptr;  // once the job has this campaign's first trial
  auto stop_ranks = [&] {
    if (c.ranks <= 1 || ranks) return;
    if (joined) joined->Broadcast(-1);
    else join()->Broadcast(-1);
  };
  const TrialInputs base = LoadCampaignInputs(c);
  const Json campaign = CampaignJson(c);
  try {
    io::CheckOutputDir(c.out, {.option = "montecarlo: --out", .own_names = CampaignOutputNames(), .force = c.force});
  } catch (...) {
    stop_ranks();
    throw;
  }
  fs::create_directories(c.out);
  const Files files(c.out);
  std::unique_ptr<FolderLock> lock;
  CampaignOutcome outcome;
  Journals journals;
  int done = 0;
  try {
    lock = std::make_unique<FolderLock>(c.out, "montecarlo: --out " + c.out);
    if (!c.resume && fs::exists(io::PartialPath(files.trials)) && !c.force) {
      throw TrialError("montecarlo: --out " + c.out + " holds a stopped campaign: add --resume to finish it, or --force "
                       "to start again there");
    }
    done = c.First() +
           (c.resume ? ResumeCampaign(c, files, campaign, &journals, &outcome.notes) : StartCampaign(files, campaign, &journals));
    outcome.resumed_from = done - c.First();
    fs::create_directories(files.workers);
    // The workers start before this process touches MuJoCo, GL or MPI (none in a joined job).
    if (!(joined && c.ranks > 1)) CheckCanForkWorkers("montecarlo");
  } catch (...) {
    stop_ranks();
    throw;
  }
  if (progress) progress(done - c.First(), c.End() - c.First(), outcome.resumed_from, 0.0);
  std::fflush(stdout);
  std::vector<pid_t> workers;
  // Rank 0's share: one worker forked before the job starts, or (a job
  // joined before, as a sweep's) this process itself, between merges.
  const int local_workers = c.ranks > 1 ? (joined ? 0 : 1) : c.jobs;
  const int stride = c.ranks > 1 ? c.ranks : c.jobs;
  for (int j = 0; j < local_workers && done + j < c.End(); ++j) {
    workers.push_back(StartWorker(base, c, files, {.first = done, .stride = stride, .offset = j}, lock->fd()));
  }
  if (c.ranks > 1) {
    ranks = joined ? joined : (owned = join()).get();
    ranks->Broadcast(done);
  }
  int own = done;
  std::function<bool()> run_own_next;
  if (joined && c.ranks > 1) {
    run_own_next = [&] {
      while (own < c.End() && fs::exists(files.WorkerFile(own))) own += c.ranks;  // kept from a stopped run
      if (own >= c.End()) return false;
      io::WriteFileAtomically(files.WorkerFile(own), RunOneTrial(base, c, own));
      own += c.ranks;
      return true;
    };
  }
  int failed = 0;
  try {
    failed = MergeInOrder(c, files, done, outcome.resumed_from, &journals, progress, ranks, run_own_next);
  } catch (const std::exception& e) {  // a full disk, a torn worker file: the other ranks end too
    if (!ranks) throw;
    ranks->Abort("mearm " + std::string(e.what()), dynamic_cast<const io::WriteError*>(&e) ? kWorkerFailed : kWorkerBadInput);
  }
  for (pid_t pid : workers) {
    if (failed) kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
  }
  const std::string stopped = "montecarlo: stopped; the finished trials are kept in " + io::PartialPath(files.trials) +
                              ": run again with --resume";
  if (failed && ranks) ranks->Abort("mearm " + stopped, failed);
  if (failed) throw CampaignStopped(stopped, failed);
  owned.reset();  // every trial is in: a job of its own ends here (MPI_Finalize), before the report's gnuplot
  // arms.csv before the commit, whose campaign.json says the campaign is whole.
  io::WriteFileAtomically(c.out + "/arms.csv", ArmsCsv(c, base.errors));
  CommitCampaign(files, &journals);
  outcome.report_incomplete = WriteReport(c.out, base.arm);
  return outcome;
}

}  // namespace mearm::trial
