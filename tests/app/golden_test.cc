// The results a redesign must not change: files written by `mearm sort` and
// `mearm montecarlo` before the trial library existed, kept in
// tests/support/golden/, against the same commands now. Byte for byte; a
// change that moves results on purpose regenerates the references and says
// why in its commit (tests/support/golden/README.md).
#include <filesystem>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "../support/csv.h"
#include "../support/run_command.h"

namespace mearm::testing {
namespace {

using Json = nlohmann::ordered_json;

const std::string kMearm = std::string(MEARM_BINARY_DIR) + "/bin/mearm";
const std::string kGolden = std::string(MEARM_SOURCE_DIR) + "/tests/support/golden";

std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/golden_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// trial.json without its wall time.
Json TrialJson(const std::string& path) {
  Json j = Json::parse(ReadFile(path));
  j.erase("wall_s");
  return j;
}

// Runs `mearm sort ARGS --json`, compares its files with the references, and
// returns what it printed.
Json SortAsBefore(const std::string& args, const std::string& golden, int exit_code) {
  const std::string out = Fresh(golden);
  const CommandResult r = RunCommand(kMearm + " sort " + args + " --json --out " + out);
  EXPECT_EQ(r.exit_code, exit_code) << r.err;
  EXPECT_EQ(ReadFile(out + "/routes.csv"), ReadFile(kGolden + "/" + golden + "/routes.csv")) << golden;
  EXPECT_EQ(TrialJson(out + "/trial.json"), TrialJson(kGolden + "/" + golden + "/trial.json")) << golden;
  return r.exit_code == exit_code ? Json::parse(r.out) : Json::object();
}

// paper12 sorted 12/12, judged by the physics.
TEST(Golden, SortPaper12) {
  const Json t = SortAsBefore("--scene paper12", "sort_paper12", 0);
  EXPECT_EQ(t["objects"], 12);
  EXPECT_EQ(t["picked"], 12);
  EXPECT_EQ(t["placed"], 12);
  EXPECT_EQ(t["routes"], 24);
  EXPECT_EQ(t["frames"], 13);  // one detection per object, one to see the table empty
  EXPECT_EQ(t["warnings"], 0);
  for (const char* c : {"red", "green", "blue"}) EXPECT_EQ(t["per_color"][c]["placed"], 4) << c;
}

TEST(Golden, SortRandomSeed5WithThePaperErrors) {
  SortAsBefore("--scene random --seed 5 --errors paper", "sort_random5_paper", 1);  // an object is lost
}

// The hardware path without hardware: the real controller, the real serial
// backend over a pty, the real firmware ELF in simavr, the twin moved by the
// pulses the firmware's pins give. (The firmware is an optional feature.)
TEST(Golden, SortPaper12ThroughTheFirmware) {
#ifndef MEARM_TEST_HAVE_HIL
  GTEST_SKIP() << "--backend hil is not in this build (gcc-avr, avr-libc, libsimavr-dev)";
#endif
  const Json t = SortAsBefore("--backend hil", "hil_paper12", 0);
  EXPECT_EQ(t["backend"], "hil");
  EXPECT_EQ(t["placed"], 12);
  EXPECT_GT(t["link"]["round_trips"].get<int>(), 1000);  // every streamed command acknowledged
  EXPECT_EQ(t["link"]["nacks"], 0);
  EXPECT_EQ(t["link"]["retries"], 0);
  EXPECT_LT(t["link"]["max_round_trip_ms"].get<double>(), 20.0);
  EXPECT_NEAR(t["sim_s"].get<double>(), 157.0, 0.5);  // the README's figure, on the MCU's clock
}

// The same files for --jobs 1 and 2 (the old build's were identical).
TEST(Golden, MonteCarloSixTrialsSeed3) {
  const std::string out = Fresh("montecarlo");
  const CommandResult r = RunCommand(kMearm + " montecarlo --trials 6 --seed 3 --jobs 2 --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string golden = kGolden + "/montecarlo_seed3";
  EXPECT_EQ(ReadFile(out + "/routes.csv"), ReadFile(golden + "/routes.csv"));
  EXPECT_EQ(ReadFile(out + "/summary.json"), ReadFile(golden + "/summary.json"));
  EXPECT_EQ(ReadFile(out + "/trials.csv"), ReadFile(golden + "/trials.csv"));  // the wall times are in timing.csv
}

}  // namespace
}  // namespace mearm::testing
