// `mearm calibrate-errors` as a user runs it: from an arm whose shoulder
// horn is 3° off (an errors file of its own), a short search over that
// offset and the shoulder's deadband on two seeds, one trial each, lowers
// the loss against the paper's targets, writes the profile it found, and
// that profile loads and runs. A resumed run reads every campaign back and
// gives the same candidates; bad settings are one line and write nothing.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include "core/json.h"

#include "../support/csv.h"
#include "../support/run_command.h"

namespace mearm::testing::calibrate_errors_cli_test {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kMearm = std::string(MEARM_BINARY_DIR) + "/bin/mearm";
const std::string kOffset = "errors.profiles.paper.arm.joint_offset_deg[1]";
const std::string kDeadband = "servos.profiles.paper.shoulder.deadband_deg";

std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/calibrate_" + name;
  fs::remove_all(dir);
  return dir;
}

// The shipped errors file with the paper arm's shoulder horn 3° off.
std::string ErrorsWithTheShoulder3DegOff(const std::string& dir) {
  std::string text = ReadFile(std::string(MEARM_SOURCE_DIR) + "/models/mearm/errors.yaml");
  const std::string paper = "  paper:\n    arm: {joint_offset_deg: [0, 0, 0, 0, 0]";
  const std::size_t at = text.find(paper);
  EXPECT_NE(at, std::string::npos) << "the paper arm's line moved: update this test";
  if (at != std::string::npos) text.replace(at, paper.size(), "  paper:\n    arm: {joint_offset_deg: [0, 3, 0, 0, 0]");
  fs::create_directories(dir);
  const std::string path = dir + "/errors.yaml";
  std::ofstream(path) << text;
  return path;
}

std::string Calibrate(const std::string& errors, const std::string& out, const std::string& extra = "") {
  return kMearm + " calibrate-errors --errors-file " + errors + " --seeds 1-2 --trials 1 --per-color 2 --stages 1 --max-evaluations 3 "
         "--param '" + kOffset + "=-4:4' --param " + kDeadband + "=0:4 --out " + out + " " + extra;
}

TEST(CliCalibrateErrors, AShortSearchLowersItsLossAndWritesAProfileThatLoads) {
  const std::string dir = Fresh("short");
  const std::string errors = ErrorsWithTheShoulder3DegOff(dir);
  const std::string out = dir + "/fit";
  const CommandResult r = RunCommand(Calibrate(errors, out));
  ASSERT_EQ(r.exit_code, 0) << r.err;

  const Json cal = Json::parse(ReadFile(out + "/calibration.json"));
  const Json& candidates = cal["candidates"];
  ASSERT_EQ(candidates.size(), 3u);  // the start, the offset +2°, then -2° (a quarter of its range)
  EXPECT_EQ(candidates[0]["values"][kOffset], "3");
  EXPECT_EQ(candidates[0]["values"][kDeadband], "1.65");  // the shipped value, as the file writes it
  EXPECT_EQ(candidates[1]["values"][kOffset], "4");
  EXPECT_EQ(candidates[2]["values"][kOffset], "1");
  for (const Json& k : candidates) {  // the loss is the sum of the targets' losses
    double sum = 0;
    for (const Json& t : k["targets"]) sum += t["loss"].get<double>();
    EXPECT_NEAR(sum, k["loss"].get<double>(), 1e-9 * sum);
    EXPECT_EQ(k["targets"].size(), 17u);
  }
  EXPECT_EQ(cal["start"], 0);
  EXPECT_EQ(cal["best"], 2);
  const double start = candidates[0]["loss"], best = candidates[2]["loss"];
  EXPECT_LT(best, 0.7 * start);  // a horn 1° off misses by far less than 3°
  EXPECT_GT(candidates[1]["loss"].get<double>(), start);  // and 4° by more
  EXPECT_EQ(cal["trials_run"], 6);
  const Csv evals = ReadCsv(out + "/evaluations.csv");
  ASSERT_EQ(evals.rows.size(), 3u);
  EXPECT_NEAR(evals.Num(2, "loss"), best, 1e-5 * best);
  // The same layouts for every candidate (common random numbers).
  EXPECT_EQ(ReadCsv(out + "/eval_000/seed_1/trials.csv").Str(0, "seed"), ReadCsv(out + "/eval_002/seed_1/trials.csv").Str(0, "seed"));
  EXPECT_NE(r.out.find("| loss |"), std::string::npos) << r.out;
  EXPECT_EQ(r.out, ReadFile(out + "/loss.md"));
  EXPECT_NE(r.out.find("3 candidates, 6 trials"), std::string::npos) << r.out;

  // The profile: both files, the fitted values set, and a campaign runs on it.
  EXPECT_NE(ReadFile(out + "/profile/errors.yaml").find("joint_offset_deg: [0, 1, 0, 0, 0]"), std::string::npos);
  EXPECT_NE(ReadFile(out + "/profile/servos.yaml").find("deadband_deg: 1.65"), std::string::npos);
  const CommandResult mc = RunCommand(kMearm + " montecarlo --trials 1 --seed 1 --per-color 2 --errors-file " + out + "/profile/errors.yaml --servos " +
                                      out + "/profile/servos.yaml --out " + dir + "/on_profile");
  ASSERT_EQ(mc.exit_code, 0) << mc.err;
  EXPECT_EQ(ReadCsv(dir + "/on_profile/trials.csv").Num(0, "offset_shoulder_deg"), 1.0);
  // It is candidate 2's seed-1 campaign, trial for trial.
  EXPECT_EQ(ReadFile(dir + "/on_profile/trials.csv"), ReadFile(out + "/eval_002/seed_1/trials.csv"));

  // Resumed: every campaign is read back, the candidates are the same.
  const std::string before = ReadFile(out + "/evaluations.csv");
  const CommandResult again = RunCommand(Calibrate(errors, out, "--resume"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(ReadFile(out + "/evaluations.csv"), before);
  // Run again without --resume or --force: refused, nothing touched.
  const CommandResult plain = RunCommand(Calibrate(errors, out));
  EXPECT_EQ(plain.exit_code, 2);
  EXPECT_NE(plain.err.find("holds a calibration: add --resume"), std::string::npos) << plain.err;
  EXPECT_EQ(ReadFile(out + "/evaluations.csv"), before);
  // Resumed with other settings: refused, nothing touched.
  const CommandResult other = RunCommand(Calibrate(errors, out, "--resume --min-step 0.125"));
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_EQ(other.ErrLines(), 1) << other.err;
  EXPECT_NE(other.err.find("--resume"), std::string::npos) << other.err;
  EXPECT_EQ(ReadFile(out + "/evaluations.csv"), before);
}

TEST(CliCalibrateErrors, BadSettingsAreOneLineNamingThemAndWriteNothing) {
  const std::string out = Fresh("bad");
  const std::string ok = " --param " + kDeadband + "=0:4 --out " + out;
  const std::pair<std::string, std::string> cases[] = {
      {"--seeds 5-1" + ok, "--seeds"},
      {"--seeds 1,x" + ok, "'x'"},
      {"--seeds 1,1" + ok, "twice"},
      {"--seeds -3" + ok, "--seeds"},
      {"--param " + kDeadband + " --out " + out, "LO:HI"},
      {"--param " + kDeadband + "=4:0 --out " + out, "LO < HI"},
      {"--param " + kDeadband + "=nan:4 --out " + out, "LO:HI"},
      {"--param " + kDeadband + "=3:4 --out " + out, "outside the range"},
      {"--param " + kDeadband + "x=0:4 --out " + out, "deadband_deg"},
      {"--param " + kDeadband + "=0:4 --param " + kDeadband + "=0:3 --out " + out, "twice"},
      {"--profile sourced --out " + out, "--param"},
      {"--stages 9" + ok, "--stages"},
      {"--trials 1000000" + ok, "--trials"},
      {"--max-evaluations 0" + ok, "--max-evaluations"},
      {"--min-step 0.5" + ok, "--min-step"},
      {"--target /etc/hostname" + ok, "/etc/hostname"},
      {"--target /nonexistent.yaml" + ok, "/nonexistent.yaml"},
  };
  for (const auto& [args, named] : cases) {
    const CommandResult r = RunCommand(kMearm + " calibrate-errors " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.ErrLines(), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

}  // namespace
}  // namespace mearm::testing::calibrate_errors_cli_test
