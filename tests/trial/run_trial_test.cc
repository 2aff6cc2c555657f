// One trial through the library, in process, on the real twin: what its
// observer hears, and what its controls do — pause (the twin's time stands
// still), stop, emergency stop, the object picked next, a jog, the pace.
#include "trial/run_trial.h"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include "sim/twin.h"
#include "trial/video.h"

namespace mearm::trial {
namespace {

std::string Layout(const std::string& name, const std::string& objects) {
  const std::string path = ::testing::TempDir() + "/" + name + ".json";
  std::ofstream(path) << "{\"objects\": [" << objects << "]}";
  return path;
}

TrialInputs OneRed() {
  TrialConfig c;
  c.layout = Layout("trial_one_red", R"({"color": "red", "x_cm": 0, "y_cm": 45})");
  return LoadTrialInputs(c);
}

TrialInputs RedAndBlue() {
  TrialConfig c;
  c.layout = Layout("trial_red_blue", R"({"color": "red", "x_cm": -4, "y_cm": 45}, {"color": "blue", "x_cm": 6, "y_cm": 50})");
  return LoadTrialInputs(c);
}

// Records what it hears; runs a callback at chosen events.
struct Listener : TrialObserver {
  int frames = 0, iterations = 0, steps = 0, routes = 0, judged = 0, ends = 0;
  double last_step_s = 0, paused_at_s = -1, resumed_at_s = -1;
  double max_true_error_cm = 0;
  std::vector<std::string> notices;
  std::function<void(const RouteRecord&)> on_route;
  std::promise<void> paused, noticed;
  void OnFrame(const cv::Mat& f, const std::vector<vision::Detection>&) override { frames += !f.empty(); }
  void OnIteration(const IterationEvent& e) override {
    ++iterations;
    if (e.true_s_cm) max_true_error_cm = std::max(max_true_error_cm, (*e.true_s_cm - e.iteration.s_B_cm).norm());
  }
  void OnStep(const sim::Twin& t) override {
    ++steps;
    last_step_s = t.time_s();
  }
  void OnRoute(const RouteRecord& r) override {
    ++routes;
    if (on_route) on_route(r);
  }
  void OnJudged(const RouteRecord&) override { ++judged; }
  void OnPaused(bool on) override {
    (on ? paused_at_s : resumed_at_s) = last_step_s;
    if (on) paused.set_value();
  }
  void OnNotice(const std::string& n) override {
    notices.push_back(n);
    if (notices.size() == 1) noticed.set_value();
  }
  void OnEnd(const TrialResult&) override { ++ends; }
};

TEST(RunTrial, TheObserverHearsEveryFrameIterationStepRouteAndJudgement) {
  Listener l;
  const TrialResult r = RunTrial(OneRed(), &l);
  EXPECT_EQ(r.end, TrialEnd::kDone);
  EXPECT_TRUE(r.Sorted());
  ASSERT_EQ(r.routes.size(), 2u);
  EXPECT_EQ(l.frames, 2);  // the object, then the empty table
  EXPECT_EQ(l.routes, 2);
  EXPECT_EQ(l.judged, 2);  // the pick when the gripper is up, the place at the end
  EXPECT_EQ(l.ends, 1);
  int route_iterations = 0;
  for (const RouteRecord& rec : r.routes) route_iterations += rec.route.iterations;
  EXPECT_GT(l.iterations, route_iterations);  // and the way home
  EXPECT_GT(l.steps, static_cast<int>(r.sim_s / 0.002 / 2));  // two steps merged at most
  EXPECT_NEAR(l.last_step_s, r.sim_s, 1e-9);
  EXPECT_LT(l.max_true_error_cm, 1.0);  // the physics' s follows the commanded one
}

// Paused from the trial's own thread, resumed from another: no simulated
// time passes between the two.
TEST(RunTrial, APauseOnTheTwinStopsItsClock) {
  TrialControls controls;
  Listener l;
  l.on_route = [&](const RouteRecord& rec) {
    if (rec.is_pick()) controls.supervisor.Pause();
  };
  std::thread resumer([&] {
    l.paused.get_future().wait();
    controls.supervisor.Resume();
  });
  const TrialResult r = RunTrial(OneRed(), &l, &controls);
  resumer.join();
  EXPECT_TRUE(r.Sorted());
  EXPECT_GT(l.paused_at_s, 0);
  EXPECT_EQ(l.resumed_at_s, l.paused_at_s);
}

TEST(RunTrial, AStopFinishesTheObjectInHand) {
  TrialControls controls;
  Listener l;
  l.on_route = [&](const RouteRecord& rec) {
    if (rec.is_pick()) controls.supervisor.Stop();
  };
  const TrialResult r = RunTrial(RedAndBlue(), &l, &controls);
  EXPECT_EQ(r.end, TrialEnd::kStopped);
  EXPECT_EQ(r.routes.size(), 2u);
  EXPECT_EQ(r.twin.placed, 1);
  EXPECT_EQ(r.twin.objects, 2);
}

// The servo targets freeze where the servos are: the arm stays put.
TEST(RunTrial, AnEmergencyStopFreezesTheTwinsServos) {
  TrialControls controls;
  Listener l;
  l.on_route = [&](const RouteRecord&) { controls.supervisor.EmergencyStop(); };
  const TrialResult r = RunTrial(OneRed(), &l, &controls);
  EXPECT_EQ(r.end, TrialEnd::kEmergencyStop);
  EXPECT_EQ(r.routes.size(), 1u);
  EXPECT_FALSE(r.Sorted());
}

TEST(RunTrial, TheObjectChosenByItsPlaceIsPickedFirst) {
  TrialControls controls;
  controls.supervisor.PickNext({6, 50});  // the blue one
  const TrialResult r = RunTrial(RedAndBlue(), nullptr, &controls);
  ASSERT_EQ(r.routes.size(), 4u);
  EXPECT_EQ(r.routes[0].route.color, "blue");
  EXPECT_EQ(r.routes[2].route.color, "red");
  EXPECT_TRUE(r.Sorted());
}

// A jog of s while paused moves the twin's arm; the trial then plans from
// where the arm is and still sorts.
TEST(RunTrial, AJogWhilePausedMovesTheTwinAndTheTrialGoesOn) {
  TrialControls controls;
  Listener l;
  bool once = false;
  l.on_route = [&](const RouteRecord& rec) {
    if (!rec.is_pick() || once) return;
    once = true;
    controls.supervisor.RequestJog({control::Jog::Kind::kEndEffector, backend::Servo::kBase, 0.0, {0.0, 0.0, 3.0}});
    controls.supervisor.Pause();
  };
  std::thread resumer([&] {
    l.noticed.get_future().wait();  // the jog has been done (or refused)
    controls.supervisor.Resume();
  });
  const TrialResult r = RunTrial(OneRed(), &l, &controls);
  resumer.join();
  ASSERT_FALSE(l.notices.empty());
  EXPECT_EQ(l.notices[0].rfind("jogged s to (", 0), 0u) << l.notices[0];
  EXPECT_GT(l.resumed_at_s, l.paused_at_s);  // the jog's motion took simulated time
  EXPECT_TRUE(r.Sorted());
}

// At a pace, the twin's time keeps to the wall clock's.
TEST(RunTrial, APaceSlowsTheTwinToItsRate) {
  TrialControls controls;
  controls.pace = 40.0;  // 40 simulated seconds a wall second
  const auto t0 = std::chrono::steady_clock::now();
  const TrialResult r = RunTrial(OneRed(), nullptr, &controls);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.Sorted());
  EXPECT_GE(wall_s, 0.9 * r.sim_s / 40.0);  // never faster than the pace
}

TEST(RunTrial, TheVideoIsH264) {
  const std::string path = ::testing::TempDir() + "/trial_video.mp4";
  VideoObserver video(path, "perspective", 5.0);
  const TrialResult r = RunTrial(OneRed(), &video);
  EXPECT_NEAR(video.frames(), 5.0 * r.sim_s, 2.0);
  cv::VideoCapture back(path);
  ASSERT_TRUE(back.isOpened());
  const int fourcc = static_cast<int>(back.get(cv::CAP_PROP_FOURCC));
  const std::string code = {static_cast<char>(fourcc & 0xff), static_cast<char>((fourcc >> 8) & 0xff),
                            static_cast<char>((fourcc >> 16) & 0xff), static_cast<char>((fourcc >> 24) & 0xff)};
  EXPECT_EQ(code, "avc1");
  EXPECT_NEAR(back.get(cv::CAP_PROP_FRAME_COUNT), video.frames(), 1.0);
  EXPECT_THROW(VideoObserver(path, "perspective", 0.0), TrialError);
  EXPECT_THROW(VideoObserver(path, "perspective", std::nan("")), TrialError);
}

// Seeded random layouts with the paper's spacing (at least 1 cm between
// objects), each sorted 12/12 by the physics with the nominal servos.
class RandomLayouts : public ::testing::TestWithParam<int> {};

TEST_P(RandomLayouts, AreSortedTwelveOfTwelve) {
  TrialConfig c;
  c.scene = "random";
  c.seed = static_cast<std::uint64_t>(GetParam());
  const TrialResult r = RunTrial(LoadTrialInputs(c));
  EXPECT_EQ(r.twin.objects, 12);
  EXPECT_EQ(r.twin.picked, 12);
  EXPECT_EQ(r.twin.placed, 12);
  EXPECT_EQ(r.warnings, 0);
  for (const ObjectOutcome& o : r.twin.outcomes) EXPECT_TRUE(o.in_bin) << o.name;
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomLayouts, ::testing::Values(1, 2));  // 20 more: Layouts/DefaultJudgements.*

// Resting objects asleep change nothing but the cost: the same routes step for
// step; the arm's double steps while everything sleeps move `s` by hundredths of a mm.
TEST(RunTrial, SleepingObjectsChangeNothingButTheTime) {
  TrialInputs on = OneRed();
  TrialInputs off = on;
  off.config.sleep = false;
  const TrialResult a = RunTrial(on), b = RunTrial(off);
  EXPECT_TRUE(a.Sorted());
  EXPECT_TRUE(b.Sorted());
  EXPECT_NEAR(a.sim_s, b.sim_s, 1e-6);
  ASSERT_EQ(a.routes.size(), 2u);
  ASSERT_EQ(b.routes.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_LT((a.routes[i].ee_cm - b.routes[i].ee_cm).norm(), 0.01) << i;
  EXPECT_LT((a.twin.outcomes[0].p_B_cm - b.twin.outcomes[0].p_B_cm).head<2>().norm(), 1.0);
}

}  // namespace
}  // namespace mearm::trial
