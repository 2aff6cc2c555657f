// A campaign in slices (`montecarlo --trials-range`, a cluster's job array)
// joined by `mearm merge`: the files of the campaign in one piece (the
// 6-trial seed-5 reference of golden/montecarlo_seed5, `--per-color 1
// --jobs 2`), and
// the slices of no one campaign refused with the trial numbers.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_command.h"

namespace mearm::testing::slices_test {
namespace {

namespace fs = std::filesystem;

const std::string kMearm = std::string(MEARM_BINARY_DIR) + "/bin/mearm";
const std::string kGolden = std::string(MEARM_SOURCE_DIR) + "/tests/support/golden/montecarlo_seed5";

std::string Slice(const std::string& range, const std::string& extra = "") {
  std::string dir = ::testing::TempDir() + "/slice_" + range;
  dir[dir.rfind(':')] = '_';
  fs::remove_all(dir);
  const CommandResult r = RunCommand(kMearm + " montecarlo --trials 6 --seed 5 --per-color 1 --trials-range " + range + extra +
                                     " --out " + dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir;
}

CommandResult Merge(const std::string& slices, const std::string& out) {
  fs::remove_all(out);
  return RunCommand(kMearm + " merge " + slices + " --out " + out);
}

void ExpectOneLine(const CommandResult& r, const std::string& line) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "mearm: " + line + "\n");
}

TEST(Slices, ThreeMergedAreTheCampaignInOnePieceAndGapsOverlapsAndOthersAreRefused) {
  const std::string a = Slice("0:2"), b = Slice("2:4", " --jobs 2"), c = Slice("4:6");
  // A slice 3:4 (its campaign.json is all merge reads before it refuses an overlap).
  const std::string d = ::testing::TempDir() + "/slice_3_4";
  fs::remove_all(d);
  fs::copy(b, d, fs::copy_options::recursive);
  const std::string b_json = ReadFile(b + "/campaign.json");
  std::ofstream(d + "/campaign.json") << b_json.substr(0, b_json.find("\"first\": 2")) << "\"first\": 3"
                                      << b_json.substr(b_json.find("\"first\": 2") + 10);
  const std::string out = ::testing::TempDir() + "/slices_merged";
  const CommandResult merged = Merge(c + " " + a + " " + b, out);  // any order
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  for (const char* file : {"routes.csv", "trials.csv", "summary.json"}) {
    EXPECT_EQ(ReadFile(out + "/" + file), ReadFile(kGolden + "/" + file)) << file;
  }
  EXPECT_EQ(ReadFile(out + "/timing.csv").substr(0, 15), "trial,wall_s\n0,");
  EXPECT_EQ(ReadFile(out + "/campaign.json").find("slice"), std::string::npos);
  EXPECT_NE(ReadFile(b + "/campaign.json").find("\"first\": 2"), std::string::npos);
  // A slice's own report counts its trials alone.
  EXPECT_NE(ReadFile(b + "/summary.json").find("\"trials\": 2,"), std::string::npos);

  const std::string bad = ::testing::TempDir() + "/slices_refused";
  ExpectOneLine(Merge(a + " " + c, bad), "merge: trials 2..3 are in no slice (" + c +
                                             " begins at trial 4): run montecarlo --trials-range 2:4 and merge it too");
  ExpectOneLine(Merge(a + " " + b + " " + d + " " + c, bad), "merge: trial 3 is in both " + b + " and " + d +
                                                                 ": give each trial once");
  ExpectOneLine(Merge(a + " " + b, bad), "merge: trials 4..5 are in no slice (the campaign has 6 trials): run "
                                         "montecarlo --trials-range 4:6 and merge it too");
  EXPECT_FALSE(fs::exists(bad));
  // A slice of another campaign (its seed), and one cut short.
  fs::copy(c, bad + "_seed", fs::copy_options::recursive);
  const std::string json = ReadFile(c + "/campaign.json");
  std::ofstream(bad + "_seed/campaign.json") << json.substr(0, json.find("\"seed\": 5")) << "\"seed\": 4"
                                             << json.substr(json.find("\"seed\": 5") + 9);
  ExpectOneLine(Merge(a + " " + b + " " + bad + "_seed", bad),
                "merge: " + bad + "_seed has seed 4, " + a + " has seed 5: slices of different campaigns");
  fs::remove_all(bad + "_seed");
  fs::copy(c, bad + "_colours", fs::copy_options::recursive);  // another layout size
  std::ofstream(bad + "_colours/campaign.json") << json.substr(0, json.find("\"per_color\": 1")) << "\"per_color\": 2"
                                                << json.substr(json.find("\"per_color\": 1") + 14);
  ExpectOneLine(Merge(a + " " + b + " " + bad + "_colours", bad),
                "merge: " + bad + "_colours has per_color 2, " + a + " has per_color 1: slices of different campaigns");
  fs::remove_all(bad + "_colours");
  fs::copy(c, bad + "_short", fs::copy_options::recursive);
  const std::string trials = ReadFile(c + "/trials.csv");
  std::ofstream(bad + "_short/trials.csv") << trials.substr(0, trials.rfind('\n', trials.size() - 2) + 1);
  const CommandResult short_slice = Merge(a + " " + b + " " + bad + "_short", bad);
  EXPECT_EQ(short_slice.exit_code, 2);
  EXPECT_NE(short_slice.err.find(bad + "_short holds 1 of its 2 trials whole"), std::string::npos) << short_slice.err;
  fs::remove_all(bad + "_short");
  // Resuming a slice with another range is refused before a trial runs.
  const CommandResult other = RunCommand(kMearm + " montecarlo --trials 6 --seed 5 --per-color 1 --trials-range 2:5 --resume --out " + b);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("--resume with --trials-range 2:5 of 6, but " + b + "/campaign.json began with 2:4 of 6"),
            std::string::npos)
      << other.err;
}

}  // namespace
}  // namespace mearm::testing::slices_test
