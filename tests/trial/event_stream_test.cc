// A trial served on a pipe (trial/event_stream.h), read back as a front end
// reads it: every route as routes.csv has it, frames whole, commands acted
// on or named, a breakpoint that holds the trial, the front end's loss an ESTOP.
#include "trial/event_stream.h"

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "trial/outputs.h"

namespace mearm::trial {
namespace {

TrialInputs RedAndBlue() {
  const std::string path = ::testing::TempDir() + "/stream_red_blue.json";
  std::ofstream(path) << R"({"objects": [{"color": "red", "x_cm": -4, "y_cm": 45}, {"color": "blue", "x_cm": 6, "y_cm": 50}]})";
  TrialConfig c;
  c.layout = path;
  return LoadTrialInputs(c);
}

struct Pipe {
  int r = -1, w = -1;
  Pipe() {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    r = fds[0], w = fds[1];
  }
  ~Pipe() { CloseRead(), CloseWrite(); }
  void CloseRead() { r >= 0 && ::close(r), r = -1; }
  void CloseWrite() { w >= 0 && ::close(w), w = -1; }
};

// Every message of a stream, read on its own thread until the writer closes.
struct Collector {
  explicit Collector(int fd) : thread([this, fd] {
    stream::Reader reader(fd);
    while (std::optional<stream::Message> m = reader.Next()) messages.push_back(std::move(*m));
  }) {}
  std::vector<stream::Message> messages;
  std::thread thread;
  std::vector<const stream::Message*> Of(const std::string& type) const {
    std::vector<const stream::Message*> out;
    for (const auto& m : messages) {
      if (m.type() == type) out.push_back(&m);
    }
    return out;
  }
};

TEST(EventStream, ATrialsEventsArriveAsItsFilesHaveThem) {
  const TrialInputs in = RedAndBlue();
  Pipe events;
  Collector got(events.r);
  TrialControls controls;
  TrialResult r;
  {
    EventStream stream(events.w, -1, &controls, Backend::kSim);
    r = RunTrial(in, &stream, &controls);
  }
  events.CloseWrite();
  got.thread.join();
  ASSERT_EQ(r.twin.placed, 2);
  ASSERT_EQ(got.Of("start").size(), 1u);
  EXPECT_GT(got.Of("start")[0]->bytes.size(), 1000u);  // the compiled model
  EXPECT_EQ(got.messages.front().type(), "start");
  EXPECT_EQ(got.messages.back().type(), "end");
  EXPECT_EQ(got.Of("end")[0]->header["end"], "done");
  // Each route as routes.csv has it, the judged ones with their success.
  const auto routes = got.Of("route"), judged = got.Of("judged");
  ASSERT_EQ(routes.size(), r.routes.size());
  ASSERT_EQ(judged.size(), r.routes.size());
  for (std::size_t i = 0; i < r.routes.size(); ++i) {
    EXPECT_EQ(routes[i]->header["record"]["route"], static_cast<int>(i) + 1);
    EXPECT_EQ(routes[i]->header["record"]["iterations"], r.routes[i].route.iterations);
  }
  std::vector<std::string> judged_csv;
  for (const auto* m : judged) judged_csv.push_back(m->header["record"]["csv"]);
  for (const RouteRecord& rec : r.routes) {
    EXPECT_NE(std::find(judged_csv.begin(), judged_csv.end(), RoutesCsvLine(rec, Backend::kSim)), judged_csv.end());
  }
  // Frames whole (w x h x 3), each detection with the table point the controller used.
  const auto frames = got.Of("frame");
  ASSERT_EQ(static_cast<int>(frames.size()), r.sorting.frames);
  EXPECT_EQ(frames[0]->bytes.size(), 640u * 480u * 3u);
  ASSERT_EQ(frames[0]->header["detections"].size(), 2u);
  const auto& red = frames[0]->header["detections"][0];
  EXPECT_EQ(red["color"], "red");
  EXPECT_NEAR(red["xy_cm"][0].get<double>(), -4.0, 0.2);
  EXPECT_NEAR(red["xy_cm"][1].get<double>(), 45.0, 0.2);
  EXPECT_NEAR(r.routes[0].route.target_cm.x(), red["xy_cm"][0].get<double>(), 1e-9);
  // One iteration message a control period; states throttled, with the twin's whole qpos.
  int iterations = 0;
  for (const RouteRecord& rec : r.routes) iterations += rec.route.iterations;
  EXPECT_GE(static_cast<int>(got.Of("iteration").size()), iterations);
  const auto states = got.Of("state");
  ASSERT_GE(states.size(), 2u);
  EXPECT_EQ(states[0]->header["qpos"].size(), got.Of("start")[0]->header["nq"].get<std::size_t>());
  ASSERT_EQ(got.Of("controller").size(), 1u);
  EXPECT_EQ(got.Of("controller")[0]->header["bins"].size(), 3u);
}

TEST(EventStream, CommandsAreActedOnOrNamed) {
  TrialControls controls;
  Pipe events;
  Collector got(events.r);
  {
    EventStream stream(events.w, -1, &controls, Backend::kSim);
    EXPECT_TRUE(stream.Apply("pause"));
    EXPECT_TRUE(controls.supervisor.paused());
    EXPECT_TRUE(stream.Apply("resume"));
    EXPECT_FALSE(controls.supervisor.paused());
    EXPECT_TRUE(stream.Apply("pace 10"));
    EXPECT_EQ(controls.pace.load(), 10.0);
    EXPECT_TRUE(stream.Apply("pick 1.5 45"));
    EXPECT_EQ(*controls.supervisor.TakePickNext(), Eigen::Vector2d(1.5, 45));
    EXPECT_TRUE(stream.Apply("jog servo elbow -5"));
    EXPECT_TRUE(stream.Apply("jog s 0 0 1"));
    EXPECT_EQ(controls.supervisor.TakeJog()->servo, backend::Servo::kElbow);
    EXPECT_EQ(controls.supervisor.TakeJog()->delta_B_cm.z(), 1.0);
    for (const char* bad : {"pace -1", "pace nan", "pick 1", "pick inf 2", "jog servo wrist 5", "break route 0",
                            "break route 1.5", "break sim -2", "dance", "pause now"}) {
      EXPECT_FALSE(stream.Apply(bad)) << bad;
    }
    EXPECT_EQ(controls.pace.load(), 10.0);
    EXPECT_FALSE(controls.supervisor.emergency_stop_requested());
    EXPECT_TRUE(stream.Apply("estop"));
    EXPECT_TRUE(controls.supervisor.emergency_stop_requested());
  }
  events.CloseWrite();
  got.thread.join();
  const auto notices = got.Of("notice");
  ASSERT_EQ(notices.size(), 10u);
  EXPECT_EQ(notices[8]->header["text"].get<std::string>().rfind("command 'dance' not understood: pause, resume", 0), 0u);
}

// "break route 1" holds the trial at route 1's end until resumed: the twin's
// time stands still meanwhile; the commands' end (the front end gone) is an ESTOP.
TEST(EventStream, ABreakpointHoldsTheTrialAndTheFrontEndsLossStopsIt) {
  const TrialInputs in = RedAndBlue();
  Pipe events, commands;
  TrialControls controls;
  std::atomic<int> held_paused{0};
  std::vector<stream::Message> messages;
  std::thread reader([&] {
    stream::Reader r(events.r);
    bool held = false;
    while (std::optional<stream::Message> m = r.Next()) {
      if (m->type() == "held") held = true;
      if (held && m->type() == "paused" && m->header["paused"] == true && held_paused++ == 0) {
        commands.CloseWrite();  // the front end goes away while the trial holds
      }
      messages.push_back(std::move(*m));
    }
  });
  TrialResult r;
  {
    EventStream stream(events.w, commands.r, &controls, Backend::kSim);
    ASSERT_TRUE(stream.Apply("break route 1"));  // as the reader applies a line
    r = RunTrial(in, &stream, &controls);
  }
  events.CloseWrite();
  reader.join();
  EXPECT_EQ(held_paused.load(), 1);
  EXPECT_EQ(r.end, TrialEnd::kEmergencyStop);
  EXPECT_EQ(r.routes.size(), 1u);
  bool saw_held = false;
  for (const auto& m : messages) saw_held |= m.type() == "held" && m.header["at"] == "route 1";
  EXPECT_TRUE(saw_held);
}

}  // namespace
}  // namespace mearm::trial
