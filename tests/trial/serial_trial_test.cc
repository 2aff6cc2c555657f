// The real-hardware path in process, without hardware: a virtual board (the
// firmware in simavr on the wall clock, on a pty) in a thread, frames the
// twin recorded as the camera, the serial backend between them.
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "hil/virtual_board.h"
#include "trial/run_trial.h"

namespace mearm::trial {
namespace {

// A board running beside the test until it goes out of scope.
struct Board {
  hil::VirtualBoard board{hil::DefaultFirmwareElf()};
  std::jthread thread{[this](std::stop_token stop) { board.Run(stop); }};
};

// Two objects sorted by the twin, every frame its controller saw recorded.
std::string RecordTwoObjects(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  TrialConfig sim;
  sim.layout = dir + "/layout.json";
  std::ofstream(sim.layout) << R"({"objects": [{"color": "red", "x_cm": -4, "y_cm": 45}, {"color": "blue", "x_cm": 5, "y_cm": 50}]})";
  sim.record_frames = dir + "/frames";
  const TrialResult r = RunTrial(LoadTrialInputs(sim));
  EXPECT_TRUE(r.Sorted());
  EXPECT_EQ(r.frames_recorded, 3);
  return dir;
}

TrialInputs OnTheBoard(const Board& b, const std::string& dir) {
  TrialConfig c;
  c.backend = Backend::kSerial;
  c.port = b.board.port();
  c.camera = dir + "/frames";
  return LoadTrialInputs(c);
}

struct Watch : TrialObserver {
  std::function<void(const RouteRecord&)> on_route;
  std::vector<LinkState> states;
  int judged = 0;
  void OnRoute(const RouteRecord& r) override {
    if (on_route) on_route(r);
  }
  void OnJudged(const RouteRecord&) override { ++judged; }
  void OnLink(const LinkState& s) override { states.push_back(s); }
};

TEST(SerialTrial, RecordedFramesAreSortedThroughTheFirmware) {
  const std::string dir = RecordTwoObjects("serial_trial_replay");
  Board board;
  Watch watch;
  const TrialResult r = RunTrial(OnTheBoard(board, dir), &watch);
  EXPECT_EQ(r.end, TrialEnd::kDone);
  EXPECT_TRUE(r.Sorted());
  EXPECT_EQ(r.seen_first, 2);
  EXPECT_EQ(r.Picks(), 2);
  EXPECT_EQ(r.Cleared(), 2);  // the next frame shows each object gone
  EXPECT_EQ(watch.judged, 2);
  ASSERT_EQ(r.routes.size(), 4u);
  EXPECT_EQ(r.replayed, 3);
  ASSERT_TRUE(r.link);
  EXPECT_GT(r.link->round_trips, 250);
  EXPECT_EQ(r.link->nacks, 0);
  for (const RouteRecord& rec : r.routes) {
    EXPECT_LT((rec.commanded_cm - rec.route.target_cm).norm(), 0.1);  // IK converged, 0.1° servo steps
    EXPECT_NEAR(rec.applied_deg[0], rec.commanded_deg[0], 0.15);     // the slew has caught up
    ASSERT_TRUE(rec.twin_cm);
    EXPECT_LT((*rec.twin_cm - rec.commanded_cm).norm(), 0.1);  // the mirror has s there too
  }
  ASSERT_GT(watch.states.size(), 200u);  // a STATE every 100 ms through a ~30 s trial
  EXPECT_EQ(watch.states.size(), r.mirror.size());
  for (const LinkState& s : watch.states) EXPECT_FALSE(s.holding);  // streamed every servo frame
}

TEST(SerialTrial, AnEmergencyStopStopsThePulses) {
  const std::string dir = RecordTwoObjects("serial_trial_estop");
  Board board;
  TrialControls controls;
  Watch watch;
  watch.on_route = [&](const RouteRecord&) { controls.supervisor.EmergencyStop(); };
  const TrialResult r = RunTrial(OnTheBoard(board, dir), &watch, &controls);
  EXPECT_EQ(r.end, TrialEnd::kEmergencyStop);
  EXPECT_EQ(r.routes.size(), 1u);
  ASSERT_FALSE(r.mirror.empty());
  EXPECT_EQ(r.mirror.back().flags & MEARM_FLAG_ESTOP, MEARM_FLAG_ESTOP);  // the board says so
  EXPECT_TRUE(watch.states.back().estop);
}

// Ctrl-C while the arm moves is an emergency stop, not a dead process.
TEST(SerialTrial, SigintIsAnEmergencyStop) {
  const std::string dir = RecordTwoObjects("serial_trial_sigint");
  Board board;
  Watch watch;
  watch.on_route = [](const RouteRecord&) { std::raise(SIGINT); };
  const TrialResult r = RunTrial(OnTheBoard(board, dir), &watch);
  EXPECT_EQ(r.end, TrialEnd::kEmergencyStop);
  EXPECT_EQ(r.mirror.back().flags & MEARM_FLAG_ESTOP, MEARM_FLAG_ESTOP);
}

// The board unplugged mid-trial: the trial ends as failed, naming why, and
// keeps what came before.
TEST(SerialTrial, ABoardLostMidTrialIsNamedAndTheTrialSoFarKept) {
  const std::string dir = RecordTwoObjects("serial_trial_lost");
  auto board = std::make_unique<Board>();
  const TrialInputs inputs = OnTheBoard(*board, dir);
  Watch watch;
  watch.on_route = [&](const RouteRecord&) { board.reset(); };  // stops and closes the board's pty
  const TrialResult r = RunTrial(inputs, &watch);
  EXPECT_EQ(r.end, TrialEnd::kFailed);
  EXPECT_TRUE(r.error.find("unplugged") != std::string::npos || r.error.find("went away") != std::string::npos ||
              r.error.find("no answer") != std::string::npos)
      << r.error;
  EXPECT_EQ(r.routes.size(), 1u);
}

}  // namespace
}  // namespace mearm::trial
