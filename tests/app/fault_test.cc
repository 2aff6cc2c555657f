// Faults the commands must survive: kills at any moment, a second campaign
// on a running one's folder, a full disk, a folder of someone else's files.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <functional>
#include <sstream>
#include <vector>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "../support/run_command.h"

namespace mearm::testing::fault_test {
namespace {

namespace fs = std::filesystem;

const std::string kMearm = std::string(MEARM_BINARY_DIR) + "/bin/mearm";

std::string Tmp(const std::string& name) {
  const std::string p = ::testing::TempDir() + "/fault_" + name;
  fs::remove_all(p);
  return p;
}

void ExpectOneLineError(const CommandResult& r, int code, const std::string& needle) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(r.ErrLines(), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

// Starts `mearm ARGS` in the background, its output dropped and SIGINT
// at its default (as in a terminal; a shell's `&` would ignore it); returns
// its pid.
pid_t StartMearm(const std::string& args) {
  std::vector<std::string> words{kMearm};
  std::istringstream in(args);
  for (std::string w; in >> w;) words.push_back(w);
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&files, 2, "/dev/null", O_WRONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t defaults;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, kMearm.c_str(), &files, &attr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  return pid;
}

// Kills `pid` with `signal` and reaps it.
void KillAndReap(pid_t pid, int signal) {
  kill(pid, signal);
  waitpid(pid, nullptr, 0);
}

bool WaitFor(const std::function<bool()>& ready, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!ready()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

int LineCount(const std::string& path) {
  const std::string text = ReadFile(path);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// Processes whose command line names `out` after --out (the campaign's
// workers are forks of it); "[-]" keeps pgrep's own shell out of the count.
int ProcessesWritingTo(const std::string& out) {
  const CommandResult r = RunCommand("pgrep -c -f -- '[-]-out " + out + "'");
  return r.out.empty() ? 0 : std::stoi(r.out);
}

// Killed (SIGKILL) at moments drawn from a seeded stream, resumed after each
// kill, a campaign ends with the files of an uninterrupted one. While it
// runs, a second campaign on its folder is refused; killed, it leaves no
// worker behind.
TEST(Faults, ACampaignKilledAtRandomMomentsAndResumedEqualsAnUninterruptedOne) {
  const std::string whole = Tmp("mc_whole"), killed = Tmp("mc_killed");
  const std::string config = "montecarlo --trials 3 --seed 6 --per-color 1 --jobs 2";
  ASSERT_EQ(RunCommand(kMearm + " " + config + " --out " + whole).exit_code, 0);
  std::mt19937 kill_at(13);  // the kill moments' seed
  for (int kill = 0; kill < 3; ++kill) {
    const pid_t pid = StartMearm(config + " --resume --out " + killed);
    // Running (its journal is there), or already done.
    ASSERT_TRUE(WaitFor([&] { return fs::exists(killed + "/trials.csv.partial") || waitpid(pid, nullptr, WNOHANG) == pid; }, 120));
    if (kill == 0) {
      ExpectOneLineError(RunCommand(kMearm + " " + config + " --resume --out " + killed), 2, "another campaign");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 2500)(kill_at)));
    KillAndReap(pid, SIGKILL);
    EXPECT_TRUE(WaitFor([&] { return ProcessesWritingTo(killed) == 0; }, 5)) << "a worker outlived its campaign";
  }
  const CommandResult last = RunCommand(kMearm + " " + config + " --resume --out " + killed);
  ASSERT_EQ(last.exit_code, 0) << last.err;
  EXPECT_EQ(ReadFile(killed + "/routes.csv"), ReadFile(whole + "/routes.csv"));
  EXPECT_EQ(ReadFile(killed + "/trials.csv"), ReadFile(whole + "/trials.csv"));
  EXPECT_EQ(LineCount(killed + "/timing.csv"), 4);
}

// A sweep of K random points killed while a point's campaign runs, then
// resumed, ends with the files of the same sweep run whole: the points (drawn
// from the seed, so the same again), every point's campaign and points.csv.
// A calibration SIGKILLed inside a candidate's campaigns, resumed, gives
// the candidates, the loss table and every campaign of one run whole (the
// search replays itself; finished campaigns are read back, the stopped one
// resumes).
TEST(Faults, ACalibrationKilledMidCandidateAndResumedEqualsAnUninterruptedOne) {
  const std::string whole = Tmp("calibrate_whole"), killed = Tmp("calibrate_killed");
  const std::string calibrate = "calibrate-errors --seeds 1-2 --trials 1 --per-color 1 --stages 1 --max-evaluations 2 "
                                "--param servos.profiles.paper.shoulder.deadband_deg=0:4 --jobs 2";
  const CommandResult first = RunCommand(kMearm + " " + calibrate + " --out " + whole);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const pid_t pid = StartMearm(calibrate + " --out " + killed);
  ASSERT_TRUE(WaitFor([&] { return fs::exists(killed + "/eval_001/seed_2") || waitpid(pid, nullptr, WNOHANG) == pid; }, 120));
  std::mt19937 kill_at(31);
  std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 800)(kill_at)));
  KillAndReap(pid, SIGKILL);
  EXPECT_TRUE(WaitFor([&] { return ProcessesWritingTo(killed) == 0; }, 5)) << "a worker outlived its calibration";
  const CommandResult resumed = RunCommand(kMearm + " " + calibrate + " --resume --out " + killed);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const char* f : {"evaluations.csv", "loss.md", "profile/servos.yaml"}) {
    EXPECT_EQ(ReadFile(killed + "/" + f), ReadFile(whole + "/" + f)) << f;
  }
  for (const char* c : {"/eval_000/seed_1/", "/eval_001/seed_1/", "/eval_001/seed_2/"}) {
    for (const char* f : {"routes.csv", "trials.csv", "summary.json"}) EXPECT_EQ(ReadFile(killed + c + f), ReadFile(whole + c + f)) << c << f;
  }
  EXPECT_EQ(resumed.out, first.out);
}

TEST(Faults, ARandomSweepKilledMidPointAndResumedEqualsAnUninterruptedOne) {
  const std::string whole = Tmp("sweep_whole"), killed = Tmp("sweep_killed");
  const std::string sweep_of = "sweep --random 3 --param servos.profiles.paper.shoulder.deadband_deg=0.5:3 "
                               "--param camera.tilt_deg=-2:2 --trials 2 --per-color 1 --jobs 2 --seed ";
  const std::string sweep = sweep_of + "10";
  const CommandResult first = RunCommand(kMearm + " " + sweep + " --out " + whole);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const pid_t pid = StartMearm(sweep + " --out " + killed);
  ASSERT_TRUE(WaitFor([&] { return fs::exists(killed + "/point_001/trials.csv.partial") || waitpid(pid, nullptr, WNOHANG) == pid; }, 120));
  std::mt19937 kill_at(29);
  std::this_thread::sleep_for(std::chrono::milliseconds(std::uniform_int_distribution<int>(0, 1000)(kill_at)));
  KillAndReap(pid, SIGKILL);
  EXPECT_TRUE(WaitFor([&] { return ProcessesWritingTo(killed) == 0; }, 5)) << "a worker outlived its sweep";
  EXPECT_FALSE(fs::exists(killed + "/points.csv"));
  ExpectOneLineError(RunCommand(kMearm + " " + sweep_of + "11 --resume --out " + killed), 2, "--resume with other parameters");
  const CommandResult resumed = RunCommand(kMearm + " " + sweep + " --resume --out " + killed);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  for (const char* f : {"sweep.json", "points.csv"}) EXPECT_EQ(ReadFile(killed + "/" + f), ReadFile(whole + "/" + f)) << f;
  for (const char* p : {"/point_000/", "/point_001/", "/point_002/"}) {
    for (const char* f : {"routes.csv", "trials.csv", "summary.json", "inputs/servos.yaml", "inputs/camera.yaml"}) {
      EXPECT_EQ(ReadFile(killed + p + f), ReadFile(whole + p + f)) << p << f;
    }
  }
  // The random points: three, each value in its range, all different.
  std::istringstream points(ReadFile(whole + "/points.csv"));
  std::string line;
  std::getline(points, line);
  EXPECT_EQ(line.rfind("point,servos.profiles.paper.shoulder.deadband_deg,camera.tilt_deg,trials,", 0), 0u) << line;
  std::vector<double> deadbands;
  while (std::getline(points, line)) {
    std::istringstream cells(line);
    std::string point, deadband, tilt;
    std::getline(cells, point, ',');
    std::getline(cells, deadband, ',');
    std::getline(cells, tilt, ',');
    EXPECT_GE(std::stod(deadband), 0.5);
    EXPECT_LE(std::stod(deadband), 3.0);
    EXPECT_GE(std::stod(tilt), -2.0);
    EXPECT_LE(std::stod(tilt), 2.0);
    for (double d : deadbands) EXPECT_NE(d, std::stod(deadband));
    deadbands.push_back(std::stod(deadband));
  }
  EXPECT_EQ(deadbands.size(), 3u);
  EXPECT_NE(ReadFile(whole + "/sweep.json").find("\"range\""), std::string::npos);
}

// A sort killed mid-trial keeps every route it ran in routes.csv.partial
// (whole rows) and leaves the earlier trial's files as they were.
TEST(Faults, ASortKilledMidTrialKeepsItsRoutesAndTheEarlierResult) {
  const std::string out = Tmp("sort_killed"), sort = "sort --scene random --seed 3 --per-color 2 --out " + out;
  ASSERT_EQ(RunCommand(kMearm + " " + sort).exit_code, 0);
  const std::string routes = ReadFile(out + "/routes.csv"), trial = ReadFile(out + "/trial.json");
  for (const int signal : {SIGKILL, SIGINT}) {
    const pid_t pid = StartMearm(sort);
    ASSERT_TRUE(WaitFor([&] { return LineCount(out + "/routes.csv.partial") >= 4; }, 120)) << signal;
    KillAndReap(pid, signal);
    EXPECT_EQ(ReadFile(out + "/routes.csv"), routes) << signal;
    EXPECT_EQ(ReadFile(out + "/trial.json"), trial) << signal;
    const std::string partial = ReadFile(out + "/routes.csv.partial");
    EXPECT_EQ(partial.substr(0, partial.find('\n')), routes.substr(0, routes.find('\n'))) << signal;
    EXPECT_EQ(partial.back(), '\n') << signal;  // whole rows only
    EXPECT_GE(LineCount(out + "/routes.csv.partial"), 4) << signal;
  }
}

// A disk that fills (a file size limit: writes fail with EFBIG, as with
// ENOSPC) is an error naming the file, exit 1; the earlier result stays.
TEST(Faults, AFullDiskIsAnErrorNamingTheFileAndKeepsTheEarlierResult) {
  const std::string out = Tmp("sort_full"), mc = Tmp("mc_full");
  ASSERT_EQ(RunCommand(kMearm + " sort --scene paper12 --out " + out).exit_code, 0);
  const std::string routes = ReadFile(out + "/routes.csv");
  const std::string limited = "bash -c 'trap \"\" XFSZ; ulimit -f 2; ";  // 2 KiB a file
  const CommandResult sort = RunCommand(limited + kMearm + " sort --scene paper12 --out " + out + "'");
  EXPECT_EQ(sort.exit_code, 1) << sort.err;
  EXPECT_NE(sort.err.find(out + "/routes.csv"), std::string::npos) << sort.err;
  EXPECT_NE(sort.err.find("cannot write it"), std::string::npos) << sort.err;
  EXPECT_EQ(ReadFile(out + "/routes.csv"), routes);
  const CommandResult campaign = RunCommand(limited + kMearm + " montecarlo --trials 2 --seed 3 --out " + mc + "'");
  EXPECT_NE(campaign.exit_code, 0) << campaign.err;
  EXPECT_NE(campaign.err.find("cannot write it"), std::string::npos) << campaign.err;
  EXPECT_FALSE(fs::exists(mc + "/summary.json"));
}

// The side outputs too: a video or recorded frames that cannot be written
// whole are an error naming them (OpenCV's writer reports no failed write:
// the video is read back), and the earlier results stay.
TEST(Faults, AVideoOrRecordedFramesOnAFullDiskAreAnErrorNamingThem) {
  const std::string out = Tmp("sort_side_full"), layout = Tmp("one_object.json");
  std::ofstream(layout) << "{\"objects\": [{\"color\": \"red\", \"x_cm\": 2.0, \"y_cm\": 45.0}]}\n";
  ASSERT_EQ(RunCommand(kMearm + " sort --layout " + layout + " --out " + out).exit_code, 0);
  const std::string routes = ReadFile(out + "/routes.csv");
  const std::string limited = "bash -c 'trap \"\" XFSZ; ulimit -f 16; ";  // 16 KiB a file: the results fit, a video or a frame does not
  const std::string video = Tmp("full_video.mp4"), frames = Tmp("full_frames");
  const CommandResult v = RunCommand(limited + kMearm + " sort --layout " + layout + " --out " + out + " --video " + video + "'");
  EXPECT_EQ(v.exit_code, 1) << v.err;
  EXPECT_EQ(v.ErrLines(), 1) << v.err;
  EXPECT_NE(v.err.find("video " + video), std::string::npos) << v.err;
  EXPECT_FALSE(fs::exists(video));
  const CommandResult f =
      RunCommand(limited + kMearm + " sort --layout " + layout + " --out " + out + " --record-frames " + frames + "'");
  EXPECT_EQ(f.exit_code, 1) << f.err;
  EXPECT_EQ(f.ErrLines(), 1) << f.err;
  EXPECT_NE(f.err.find(frames + "/frame_0000.png: cannot write it"), std::string::npos) << f.err;
  EXPECT_FALSE(fs::exists(frames + "/frame_0000.png"));
  EXPECT_EQ(ReadFile(out + "/routes.csv"), routes);
}

// --out holding a user's files, or another command's results, is refused
// before anything runs, unless --force; the same command's results are
// replaced.
TEST(Faults, AnOutFolderOfOtherFilesIsRefusedUnlessForced) {
  const std::string out = Tmp("users_folder");
  fs::create_directories(out);
  std::ofstream(out + "/thesis.tex") << "my work\n";
  ExpectOneLineError(RunCommand(kMearm + " sort --scene paper12 --out " + out), 2, "thesis.tex");
  ExpectOneLineError(RunCommand(kMearm + " montecarlo --trials 1 --out " + out), 2, "--force");
  EXPECT_EQ(ReadFile(out + "/thesis.tex"), "my work\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 1);
  std::ofstream(out + "/thesis.tex").close();
}

}  // namespace
}  // namespace mearm::testing::fault_test
