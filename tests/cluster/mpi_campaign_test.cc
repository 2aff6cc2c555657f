// Campaigns over MPI ranks, as a user starts them: Open MPI's mpirun, the
// real mearm binary on every rank. The reference is the 6-trial seed-5
// campaign of tests/support/golden/montecarlo_seed5, written by `--jobs 2`
// without MPI (Slices holds it for slices merged): the same bytes from 3 ranks, from 1, and from a job whose rank was killed and that
// --resume finished.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/run_command.h"

namespace mearm::testing {
namespace {

namespace fs = std::filesystem;

const std::string kMearm = std::string(MEARM_BINARY_DIR) + "/bin/mearm";
const std::string kGolden = std::string(MEARM_SOURCE_DIR) + "/tests/support/golden/montecarlo_seed5";
const std::string kCampaign = " montecarlo --trials 6 --seed 5 --per-color 1";

#ifdef MEARM_TEST_MPIEXEC
// As root in a container: the flags VERIFIED.md names. A process that joins
// an MPI job is not leak-checked: Open MPI keeps its plugins' allocations to
// the end and unloads the plugins, so LeakSanitizer reports them from an
// unknown module that no suppression can name (Open MPI ships a valgrind
// suppression file for the same reason). `-n 1` never starts MPI: checked.
const std::string kMpirunOne = std::string("OMPI_MCA_btl_vader_single_copy_mechanism=none ") + MEARM_TEST_MPIEXEC +
                               " --oversubscribe --allow-run-as-root";
const std::string kMpirun = "LSAN_OPTIONS=detect_leaks=0 " + kMpirunOne;
#define MEARM_NEEDS_MPI()
#else
const std::string kMpirun, kMpirunOne;
#define MEARM_NEEDS_MPI() GTEST_SKIP() << "this build has no MPI (README: Optional features)"
#endif

std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/mpi_" + name;
  fs::remove_all(dir);
  return dir;
}

// The campaign's files, the wall-time log aside, against the reference.
void ExpectTheReferenceCampaign(const std::string& dir) {
  for (const char* file : {"routes.csv", "trials.csv", "summary.json"}) {
    EXPECT_EQ(ReadFile(dir + "/" + file), ReadFile(kGolden + "/" + file)) << file;
  }
  EXPECT_TRUE(fs::exists(dir + "/report.html"));
  EXPECT_FALSE(fs::exists(dir + "/trials.csv.partial"));
  EXPECT_FALSE(fs::exists(dir + "/.workers"));
}

int Lines(const std::string& text) {
  int n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(MpiCampaign, ThreeRanksAndOneRankWriteTheFilesOfTwoJobsWithoutMpi) {
  MEARM_NEEDS_MPI();
  const std::string three = Fresh("three"), one = Fresh("one");
  const CommandResult r3 = RunCommand(kMpirun + " -n 3 " + kMearm + kCampaign + " --out " + three);
  ASSERT_EQ(r3.exit_code, 0) << r3.err;
  EXPECT_NE(r3.err.find("6 trials, seed 5, profile paper, area admitted, 1 of each colour, 3 MPI ranks"), std::string::npos) << r3.err;
  EXPECT_EQ(Lines(r3.out), 0) << r3.out;  // the other ranks print nothing
  ExpectTheReferenceCampaign(three);
  EXPECT_EQ(Lines(ReadFile(three + "/timing.csv")), 7);  // a wall time for every trial, once
  // One rank never starts MPI (the job's place is read before MPI_Init), so
  // it may fork workers: `-n 1 --jobs 2`, the campaign's last two trials as
  // a slice, are the reference's rows.
  const CommandResult r1 = RunCommand(kMpirunOne + " -n 1 " + kMearm + kCampaign + " --trials-range 4:6 --jobs 2 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const std::string trials = ReadFile(kGolden + "/trials.csv"), routes = ReadFile(kGolden + "/routes.csv");
  EXPECT_EQ(ReadFile(one + "/trials.csv"), trials.substr(0, trials.find('\n') + 1) + trials.substr(trials.find("\n4,") + 1));
  EXPECT_EQ(ReadFile(one + "/routes.csv"), routes.substr(0, routes.find('\n') + 1) + routes.substr(routes.find("\n4,") + 1));
  // The plot script names the plots, not a process's temporary files.
  EXPECT_NE(ReadFile(three + "/plots/plots.gp").find("set output 'error_pdf.png'"), std::string::npos);
  EXPECT_EQ(ReadFile(three + "/plots/plots.gp").find(".tmp-"), std::string::npos);
}

// Rank 2 killed once rank 0 has merged its first trial (rank 2 is then in
// its first or second trial of two: ranks 1 and 2 can finish theirs while
// rank 0 runs its own second, so waiting for two merged trials raced them):
// Open MPI ends the job, rank 0's journals keep what it merged, and
// --resume on 2 ranks finishes it with no trial lost or run twice.
TEST(MpiCampaign, AKilledRankLosesNoTrialOnceResumed) {
  MEARM_NEEDS_MPI();
  const std::string dir = Fresh("killed");
  const std::string script =
      kMpirun + " -n 3 " + kMearm + kCampaign + " --out " + dir + " > " + dir + ".log 2>&1 & job=$!\n" +
      "for i in $(seq 1200); do [ \"$(cat " + dir + "/trials.csv.partial 2>/dev/null | wc -l)\" -ge 2 ] && break; "
      "sleep 0.1; done\n"
      "for p in $(pgrep -f -- '--out " + dir + "$'); do\n"
      "  tr '\\0' '\\n' < /proc/$p/environ 2>/dev/null | grep -qx OMPI_COMM_WORLD_RANK=2 && kill -9 $p && echo killed\n"
      "done\nwait $job; echo \"mpirun $?\"\n";
  std::ofstream(dir + ".sh") << script;
  const CommandResult killed = RunCommand("bash " + dir + ".sh");
  ASSERT_NE(killed.out.find("killed"), std::string::npos) << killed.out << ReadFile(dir + ".log");
  EXPECT_EQ(killed.out.find("mpirun 0"), std::string::npos) << killed.out;
  const int kept = Lines(ReadFile(dir + "/trials.csv.partial")) - 1;
  EXPECT_GE(kept, 1);
  EXPECT_LT(kept, 6);
  const CommandResult resumed = RunCommand(kMpirun + " -n 2 " + kMearm + kCampaign + " --resume --out " + dir);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("2 MPI ranks, resuming at trial "), std::string::npos) << resumed.err;
  ExpectTheReferenceCampaign(dir);
  EXPECT_EQ(Lines(ReadFile(dir + "/timing.csv")), 7);
}

// The 2×2 sweep of tests/support/golden/sweep_2x2 (CliSweep holds it for
// --jobs 2 without MPI, which is also what `mpirun -n 1` runs: one rank
// never starts MPI) on 3 ranks: the same files, every point.
TEST(MpiSweep, ThreeRanksWriteTheFilesOfTwoJobsWithoutMpi) {
  MEARM_NEEDS_MPI();
  const std::string golden = std::string(MEARM_SOURCE_DIR) + "/tests/support/golden/sweep_2x2";
  const std::string sweep = " sweep --param servos.profiles.paper.shoulder.deadband_deg=0.5,3 "
                            "--param errors.profiles.nominal.lux[0]=500,900 --trials 1 --seed 5 --per-color 1";
  for (const std::string& ranks : {std::string("3")}) {
    const std::string out = Fresh("sweep_" + ranks);
    const CommandResult r = RunCommand((ranks == "1" ? kMpirunOne : kMpirun) + " -n " + ranks + " " + kMearm + sweep +
                                       " --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(ReadFile(out + "/points.csv"), ReadFile(golden + "/points.csv")) << ranks;
    for (int k = 0; k < 4; ++k) {
      for (const char* f : {"routes.csv", "trials.csv", "summary.json"}) {
        const std::string point = "/point_00" + std::to_string(k) + "/";
        EXPECT_EQ(ReadFile(out + point + f), ReadFile(golden + point + f)) << ranks << " ranks, point " << k << " " << f;
      }
    }
    if (ranks == "3") {
      EXPECT_NE(r.err.find("point 4 of 4, 1 trial, seed 5, 3 MPI ranks"), std::string::npos) << r.err;
    }
  }
}

// A calibration over 2 ranks (each candidate's campaigns spread over the
// job, rank 0 telling every rank each loss so that all take the same
// steps) scores the candidates a single machine scores.
TEST(MpiCalibration, TwoRanksScoreTheCandidatesOfOneMachine) {
  MEARM_NEEDS_MPI();
  const std::string calibrate = " calibrate-errors --seeds 3 --trials 2 --per-color 1 --stages 1 --max-evaluations 2 "
                                "--param servos.profiles.paper.shoulder.deadband_deg=0:4";
  const std::string one = Fresh("calibrate_one"), two = Fresh("calibrate_two");
  const CommandResult r1 = RunCommand(kMearm + calibrate + " --jobs 2 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  const CommandResult r2 = RunCommand(kMpirun + " -n 2 " + kMearm + calibrate + " --out " + two);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(ReadFile(two + "/evaluations.csv"), ReadFile(one + "/evaluations.csv"));
  EXPECT_EQ(ReadFile(two + "/loss.md"), ReadFile(one + "/loss.md"));
  EXPECT_EQ(ReadFile(two + "/eval_001/seed_3/trials.csv"), ReadFile(one + "/eval_001/seed_3/trials.csv"));
  EXPECT_EQ(ReadFile(two + "/eval_001/seed_3/routes.csv"), ReadFile(one + "/eval_001/seed_3/routes.csv"));
  EXPECT_EQ(r2.out, r1.out);  // rank 0 alone prints the table
}

// What a rank is given is checked before any trial: one line, exit 2.
TEST(MpiCampaign, JobsUnderSeveralRanksAndABrokenEnvironmentAreRefused) {
  MEARM_NEEDS_MPI();
  const std::string dir = Fresh("refused");
  const CommandResult jobs = RunCommand(kMpirun + " -n 2 " + kMearm + kCampaign + " --jobs 2 --out " + dir);
  EXPECT_EQ(jobs.exit_code, 2) << jobs.err;
  EXPECT_NE(jobs.err.find("montecarlo: --jobs 2 under mpirun with 2 ranks: give one rank a core"), std::string::npos)
      << jobs.err;
  EXPECT_FALSE(fs::exists(dir));
  const CommandResult env = RunCommand("OMPI_COMM_WORLD_RANK=0 OMPI_COMM_WORLD_SIZE=many " + kMearm + kCampaign +
                                       " --out " + dir);
  EXPECT_EQ(env.exit_code, 2);
  EXPECT_EQ(env.err, "mearm: montecarlo: OMPI_COMM_WORLD_SIZE='many' must be an integer in 1..65536: start ranks with "
                     "mpirun, which sets it\n");
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
}  // namespace mearm::testing
