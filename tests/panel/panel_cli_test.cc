// The control panel as a user runs it, under Xvfb: a script of clicks keyed
// to the trial's events plays into the real window (GLFW, Dear ImGui,
// MuJoCo through GLX) while the trial runs as `mearm sort` in its child.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include "core/json.h"
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../support/csv.h"
#include "../support/run_command.h"
#include "../support/virtual_board.h"

namespace mearm::testing {
namespace {

using Json = nlohmann::json;

const std::string kBin = std::string(MEARM_BINARY_DIR) + "/bin";
const std::string kMearm = kBin + "/mearm";
const std::string kPanel = kBin + "/mearm-panel";

#define REQUIRE_PANEL()                                                                                  \
  do {                                                                                                   \
    if (RunCommand("command -v xvfb-run").exit_code != 0) GTEST_SKIP() << "xvfb-run is not installed";   \
    if (RunCommand("test -x " + kPanel).exit_code != 0) GTEST_SKIP() << "mearm-panel was not built";     \
  } while (false)

std::string Fresh(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/panel_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Runs `command` under Xvfb and returns its own exit code (xvfb-run's may
// be its own: "problem while cleaning up temporary directory").
CommandResult UnderXvfb(const std::string& dir, const std::string& command) {
  std::ofstream(dir + "/xvfb_cmd.sh") << command << "\necho $? > " << dir << "/xvfb_rc\n";
  std::filesystem::remove(dir + "/xvfb_rc");
  CommandResult r = RunCommand("ASAN_OPTIONS=detect_leaks=0 timeout 600 xvfb-run -a -s '-screen 0 1600x1000x24' bash " +
                               dir + "/xvfb_cmd.sh");
  const std::string rc = ReadFile(dir + "/xvfb_rc");
  if (!rc.empty()) r.exit_code = std::stoi(rc);
  return r;
}

// Plays `script` in the panel (the window under Xvfb); its files go to DIR/out.
CommandResult Panel(const std::string& dir, const std::string& script, const std::string& options = "") {
  std::ofstream(dir + "/script.txt") << script;
  return UnderXvfb(dir, kPanel + " --max-frames 10000 --script " + dir + "/script.txt --out " + dir + "/out " + options);
}

Json ReadJson(const std::string& path) { return Json::parse(ReadFile(path)); }

// routes.csv rows as lines, the header dropped.
std::vector<std::string> Rows(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::vector<std::string> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) rows.push_back(line);
  return rows;
}

// A row without its `success` cell (the second last): a route cut by an ESTOP is judged at the cut.
std::string WithoutSuccess(const std::string& row) {
  const std::size_t last = row.rfind(','), before = row.rfind(',', last - 1);
  return row.substr(0, before) + row.substr(last);
}

TEST(Panel, ScriptedRunPausesHoldsStillResumesAndEstopsLikeSort) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("pause_estop");
  const CommandResult r = Panel(dir,
                                "start: click Connect\n"
                                "connected: click Start\n"
                                "after route 3: click Pause; screenshot paused_a\n"
                                "after 50 frames: screenshot paused_b; click Resume\n"
                                "after route 5: click ESTOP\n"
                                "end: screenshot final\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Paused: over 50 UI frames the twin's simulated time and `s` stand still.
  const Json a = ReadJson(dir + "/out/paused_a.json"), b = ReadJson(dir + "/out/paused_b.json");
  EXPECT_TRUE(a["paused"].get<bool>());
  EXPECT_GE(b["ui_frame"].get<int>() - a["ui_frame"].get<int>(), 50);
  EXPECT_EQ(a["sim_s"].get<double>(), b["sim_s"].get<double>());
  EXPECT_EQ(a["s_cm"], b["s_cm"]);
  EXPECT_GT(a["sim_s"].get<double>(), 10.0);  // three routes ran
  EXPECT_EQ(a["routes"].get<int>(), 3);
  // The ESTOP ended the trial, its files written as sort writes them.
  const Json t = ReadJson(dir + "/out/trial/trial.json");
  EXPECT_EQ(t["end"], "emergency stop");
  const std::vector<std::string> panel_rows = Rows(dir + "/out/trial/routes.csv");
  ASSERT_GE(panel_rows.size(), 5u);
  ASSERT_LE(panel_rows.size(), 6u);
  // The routes that ran are `mearm sort`'s first routes, cell for cell.
  const std::string ref = dir + "/sort";
  ASSERT_EQ(RunCommand(kMearm + " sort --scene paper12 --out " + ref).exit_code, 0);
  const std::vector<std::string> sort_rows = Rows(ref + "/routes.csv");
  for (std::size_t i = 0; i < panel_rows.size(); ++i) {
    if (i + 1 < panel_rows.size()) {
      EXPECT_EQ(panel_rows[i], sort_rows.at(i)) << "route " << i + 1;
    } else {
      EXPECT_EQ(WithoutSuccess(panel_rows[i]), WithoutSuccess(sort_rows.at(i))) << "route " << i + 1;
    }
  }
  const Json stats = ReadJson(dir + "/out/panel.json");
  EXPECT_EQ(stats["trial_end"], "emergency stop");
  EXPECT_EQ(stats["trial_exit"], 1);  // sort's exit: objects left unsorted
}

// The camera pane shows the detections (the overlay's magenta dot at every
// centroid) and the 3D pane shows the twin (its pixels vary; a blank pane's do not).
TEST(Panel, PanesShowTheDetectionsAndTheTwin) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("panes");
  const CommandResult r = Panel(dir,
                                "start: screenshot blank; click Connect\n"
                                "connected: click Start\n"
                                "after route 1: screenshot shown; click ESTOP\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json shot = ReadJson(dir + "/out/shown.json");
  const cv::Mat img = cv::imread(dir + "/out/shown.png"), blank = cv::imread(dir + "/out/blank.png");
  ASSERT_FALSE(img.empty());
  ASSERT_EQ(shot["detections"].size(), 12u);  // paper12's first frame
  for (const Json& d : shot["detections"]) {
    const int x = static_cast<int>(std::lround(d["x_win"].get<double>()));
    const int y = static_cast<int>(std::lround(d["y_win"].get<double>()));
    const cv::Vec3b px = img.at<cv::Vec3b>(y, x);  // BGR
    EXPECT_GT(px[0], 200) << d;
    EXPECT_LT(px[1], 60) << d;
    EXPECT_GT(px[2], 200) << d;
  }
  const cv::Rect twin(0, 30, 700, 480);
  cv::Scalar mean, std_shown, std_blank;
  cv::meanStdDev(img(twin), mean, std_shown);
  cv::meanStdDev(blank(twin), mean, std_blank);
  EXPECT_LT(std_blank[0] + std_blank[1] + std_blank[2], 3.0);
  EXPECT_GT(std_shown[0] + std_shown[1] + std_shown[2], 30.0);
}

// A click on the blue object at its pixel makes it the next route's target
// (the paper's order would take a red one next).
TEST(Panel, AClickOnTheBlueObjectPicksItNext) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("click");
  const CommandResult r = Panel(dir,
                                "start: click Connect\n"
                                "connected: click Start\n"
                                "after route 2: click object blue; screenshot clicked\n"
                                "after route 3: click ESTOP\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json shot = ReadJson(dir + "/out/clicked.json");
  EXPECT_NE(shot["next"].get<std::string>().find("next: blue"), std::string::npos) << shot["next"];
  const Csv routes = ReadCsv(dir + "/out/trial/routes.csv");
  ASSERT_GE(routes.rows.size(), 3u);
  EXPECT_EQ(routes.Str(2, "color"), "blue");
  EXPECT_EQ(routes.Str(2, "step"), "pick");
  double nearest = 1e9;  // the clicked object: the first blue one in the frame shown
  for (const Json& d : shot["detections"]) {
    if (d["color"] != "blue") continue;
    nearest = std::hypot(d["xy_cm"][0].get<double>() - routes.Num(2, "target_x_cm"),
                         d["xy_cm"][1].get<double>() - routes.Num(2, "target_y_cm"));
    break;
  }
  EXPECT_LT(nearest, 0.05);
}

// Jogs while paused: a joint and `s` move, a jog past a limit is refused
// with the reason shown; the trial then goes on and sorts both objects.
TEST(Panel, JogsWhilePausedMoveOrAreRefusedWithTheReason) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("jog");
  std::ofstream(dir + "/layout.json")
      << R"({"objects": [{"color": "red", "x_cm": -4, "y_cm": 45}, {"color": "blue", "x_cm": 5, "y_cm": 50}]})";
  const CommandResult r = Panel(dir,
                                "start: click Connect\n"
                                "connected: click Start\n"
                                "after route 2: click Pause; set servo base; set jog_deg 5; click joint +\n"
                                "after notice 1: set jog_deg 400; click joint +\n"
                                "after notice 2: set jog_cm 1; click s z+\n"
                                "after notice 3: screenshot jogged; click Resume\n"
                                "end: screenshot final\n",
                                "--layout " + dir + "/layout.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json shot = ReadJson(dir + "/out/jogged.json");
  const std::vector<std::string> notices = shot["notices"];
  ASSERT_EQ(notices.size(), 3u) << shot["notices"];
  EXPECT_EQ(notices[0], "jogged servo 1 by 5.00 deg");
  EXPECT_EQ(notices[1].rfind("jog refused: theta1 would be", 0), 0u) << notices[1];
  EXPECT_NE(notices[1].find("beyond its limits"), std::string::npos) << notices[1];
  EXPECT_EQ(notices[2].rfind("jogged s to (", 0), 0u) << notices[2];
  const Json t = ReadJson(dir + "/out/trial/trial.json");
  EXPECT_EQ(t["placed"], 2);
  EXPECT_EQ(t["end"], "done");
}

// Closing the window while a trial runs stops it with an ESTOP, its files written.
TEST(Panel, ClosingTheWindowMidTrialStopsTheTrialWithAnEstop) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("close");
  const CommandResult r = Panel(dir, "start: click Connect\nconnected: click Start\nafter route 1: quit\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json t = ReadJson(dir + "/out/trial/trial.json");
  EXPECT_EQ(t["end"], "emergency stop");
  EXPECT_EQ(t["routes"], 1);
  EXPECT_EQ(ReadJson(dir + "/out/panel.json")["trial_exit"], 1);
}

// Connect again after a trial: a fresh trial, its own model, frames and routes.
TEST(Panel, ASecondConnectRunsAFreshTrial) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("again");
  std::ofstream(dir + "/layout.json") << R"({"objects": [{"color": "green", "x_cm": 2, "y_cm": 47}]})";
  const CommandResult r = Panel(dir,
                                "start: click Connect\nconnected: click Start\nend: screenshot first\n"
                                "after 1 frames: click Connect\nconnected: click Start\nend: screenshot second\n",
                                "--layout " + dir + "/layout.json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json first = ReadJson(dir + "/out/first.json"), second = ReadJson(dir + "/out/second.json");
  EXPECT_EQ(first["routes"], 2);
  EXPECT_EQ(second["routes"], 2);
  EXPECT_EQ(second["frame"], 2);  // the second trial's frames, counted afresh
  EXPECT_EQ(second["phase"], "ended: done");
  const cv::Mat img = cv::imread(dir + "/out/second.png");
  cv::Scalar mean, std_twin;
  cv::meanStdDev(img(cv::Rect(0, 30, 700, 480)), mean, std_twin);
  EXPECT_GT(std_twin[0] + std_twin[1] + std_twin[2], 30.0);  // the twin drawn again
}

void ExpectOneLineError(const CommandResult& r, int code, const std::string& has) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(r.ErrLines(), 1) << r.err;
  EXPECT_NE(r.err.find(has), std::string::npos) << r.err;
}

TEST(Panel, BadInputIsOneLineAndExit2) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("bad");
  ExpectOneLineError(RunCommand(kPanel + " --script " + dir + "/none.txt --out " + dir + "/o"), 2,
                     "mearm-panel: script " + dir + "/none.txt: cannot be read");
  std::ofstream(dir + "/bad.txt") << "start: click Connect\nafter 3 seconds: quit\n";
  ExpectOneLineError(RunCommand(kPanel + " --script " + dir + "/bad.txt --out " + dir + "/o"), 2,
                     "bad.txt:2: 'after 3 seconds' is not a trigger");
  std::ofstream(dir + "/ok.txt") << "start: quit\n";
  std::ofstream(dir + "/file") << "x";
  ExpectOneLineError(RunCommand(kPanel + " --script " + dir + "/ok.txt --out " + dir + "/file"), 2, "--out");
  ExpectOneLineError(RunCommand(kPanel + " --pace 5 --script " + dir + "/ok.txt"), 2, "--pace");
  ExpectOneLineError(RunCommand("env -u DISPLAY " + kPanel + " --script " + dir + "/ok.txt --out " + dir + "/o"), 2,
                     "mearm-panel: no display");
  // `mearm panel` is the same program.
  ExpectOneLineError(RunCommand(kMearm + " panel --script " + dir + "/none.txt"), 2, "cannot be read");
  const CommandResult quits = UnderXvfb(dir, kPanel + " --script " + dir + "/ok.txt --out " + dir + "/o");
  EXPECT_EQ(quits.exit_code, 0) << quits.err;
}

// A trial that cannot start (a scene that is not there) is shown in the
// window with sort's own one line; a script waiting for it fails, naming its step.
TEST(Panel, ATrialThatCannotStartIsShownNotACrash) {
  REQUIRE_PANEL();
  const std::string dir = Fresh("no_scene");
  const CommandResult r = Panel(dir, "start: click Connect\nend: screenshot failed\nconnected: quit\n",
                                "--scene nosuch");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("script.txt:3: 'connected: quit' never came (the trial ended first)"), std::string::npos)
      << r.err;
  const Json shot = ReadJson(dir + "/out/failed.json");
  EXPECT_EQ(shot["phase"], "trial gone (exit 2)");
  EXPECT_NE(shot["trial_error"].get<std::string>().find("nosuch"), std::string::npos) << shot;
}

// sort's serving options checked before anything runs.
TEST(Panel, SortsServingOptionsAreChecked) {
  const std::string out = " --out " + Fresh("serve_bad") + "/o";
  ExpectOneLineError(RunCommand(kMearm + " sort --events-fd 1" + out), 2,
                     "sort: --events-fd 1: not an open descriptor above 2");
  ExpectOneLineError(RunCommand(kMearm + " sort --events-fd 77" + out), 2, "sort: --events-fd 77");
  ExpectOneLineError(RunCommand(kMearm + " sort --events-fd 3 --commands-fd 78 3>/dev/null" + out), 2,
                     "sort: --commands-fd 78: not an open descriptor");
  ExpectOneLineError(RunCommand(kMearm + " sort --commands-fd 0" + out), 2, "--commands-fd needs --events-fd");
  ExpectOneLineError(RunCommand(kMearm + " sort --events-fd 3 --start-paused 3>/dev/null" + out), 2,
                     "--start-paused needs --commands-fd");
  ExpectOneLineError(RunCommand(kMearm + " sort --pace -1" + out), 2, "sort: --pace");
  ExpectOneLineError(RunCommand(kMearm + " sort --pace nan" + out), 2, "--pace");
  // Served to a file, the stream holds the whole trial (its end last), the trial's own files beside.
  const std::string dir = Fresh("serve_file");
  std::ofstream(dir + "/one.json") << R"({"objects": [{"color": "red", "x_cm": 0, "y_cm": 45}]})";
  const CommandResult r = RunCommand(kMearm + " sort --layout " + dir + "/one.json --events-fd 3 --out " + dir +
                                     "/o 3>" + dir + "/events.bin");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string events = ReadFile(dir + "/events.bin");
  EXPECT_EQ(events.rfind("{\"backend\":\"sim\"", 0), 0u) << events.substr(0, 80);
  EXPECT_NE(events.find("\"type\":\"end\""), std::string::npos);
}

// The firmware in simavr over a pty drives the twin (hil): paper12 sorted
// 12/12, the link's state shown (armed, reset cause, round trips).
TEST(Panel, HilSortsPaper12AndShowsTheLink) {
  REQUIRE_PANEL();
#ifndef MEARM_TEST_HAVE_HIL
  GTEST_SKIP() << "--backend hil is not in this build (gcc-avr, avr-libc, libsimavr-dev)";
#endif
  const std::string dir = Fresh("hil");
  const CommandResult r = Panel(dir,
                                "start: click Connect\n"
                                "connected: click Start\n"
                                "after route 2: screenshot link\n"
                                "end: screenshot final\n",
                                "--backend hil");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json t = ReadJson(dir + "/out/trial/trial.json");
  EXPECT_EQ(t["backend"], "hil");
  EXPECT_EQ(t["placed"], 12);
  EXPECT_EQ(t["end"], "done");
  const Json shot = ReadJson(dir + "/out/link.json");
  ASSERT_TRUE(shot.contains("link")) << shot;
  EXPECT_TRUE(shot["link"]["armed"].get<bool>());
  EXPECT_FALSE(shot["link"]["estop"].get<bool>());
  EXPECT_GT(shot["link"]["round_trips"].get<int>(), 100);
  EXPECT_EQ(ReadJson(dir + "/out/final.json")["phase"], "ended: done");
}

// The virtual board needs the firmware and simavr (an optional feature).
#define REQUIRE_BOARD()                                                                                   \
  do {                                                                                                    \
    REQUIRE_PANEL();                                                                                      \
    const CommandResult probe = RunCommand(kMearm + " board --seconds 0.01");                             \
    if (probe.exit_code == 2 && probe.err.find("not in this build") != std::string::npos) {             \
      GTEST_SKIP() << probe.err;                                                                          \
    }                                                                                                     \
  } while (false)

// A fresh folder DIR with DIR/frames: the frames the twin's controller saw
// sorting a red and a blue object (they stand in for the real camera).
std::string WithRecordedFrames(const std::string& name) {
  const std::string dir = Fresh(name);
  std::ofstream(dir + "/layout.json")
      << R"({"objects": [{"color": "red", "x_cm": -4, "y_cm": 45}, {"color": "blue", "x_cm": 5, "y_cm": 50}]})";
  EXPECT_EQ(RunCommand(kMearm + " sort --layout " + dir + "/layout.json --record-frames " + dir + "/frames --out " +
                       dir + "/sim").exit_code, 0);
  return dir;
}

// The real-arm path on a virtual board: the panel connects, two routes run
// (frames the twin recorded stand in for the camera), and ESTOP stops the
// pulses: the board's last STATE says so.
TEST(Panel, SerialOnAVirtualBoardRunsTwoRoutesAndEstopStopsThePulses) {
  REQUIRE_BOARD();
  const std::string dir = WithRecordedFrames("serial");
  std::ofstream(dir + "/script.txt") << "start: click Connect\n"
                                        "connected: click Start\n"
                                        "after route 2: screenshot armed; click ESTOP\n"
                                        "end: screenshot final\n";
  std::ofstream(dir + "/panel.sh") << kPanel << " --max-frames 10000 --script " << dir << "/script.txt --out " << dir
                                    << "/out --backend serial --port " << dir << "/uno --camera " << dir << "/frames\n"
                                    << "echo $? > " << dir << "/panel_rc\n";
  CommandResult r = WithBoard(kMearm, dir + "/uno",
                              "ASAN_OPTIONS=detect_leaks=0 timeout 300 xvfb-run -a -s '-screen 0 1600x1000x24' bash " +
                                  dir + "/panel.sh");
  if (!ReadFile(dir + "/panel_rc").empty()) r.exit_code = std::stoi(ReadFile(dir + "/panel_rc"));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const Json t = ReadJson(dir + "/out/trial/trial.json");
  EXPECT_EQ(t["backend"], "serial");
  EXPECT_EQ(t["end"], "emergency stop");
  EXPECT_EQ(t["routes"], 2);
  EXPECT_TRUE(ReadJson(dir + "/out/armed.json")["link"]["armed"].get<bool>());
  const Json final_shot = ReadJson(dir + "/out/final.json");
  EXPECT_TRUE(final_shot["link"]["estop"].get<bool>()) << final_shot;
  EXPECT_FALSE(final_shot["link"]["armed"].get<bool>());
  const Csv mirror = ReadCsv(dir + "/out/trial/mirror.csv");
  ASSERT_FALSE(mirror.rows.empty());
  EXPECT_EQ(static_cast<int>(mirror.Num(mirror.rows.size() - 1, "flags")) & 0x08, 0x08) << "MEARM_FLAG_ESTOP";
}

// The board unplugged mid-trial (its process killed once route 1 has ended):
// the window shows sort's line with the fix, the routes so far are kept, no crash.
TEST(Panel, ABoardLostMidTrialIsShownWithTheFix) {
  REQUIRE_BOARD();
  const std::string dir = WithRecordedFrames("lost_board");
  std::ofstream(dir + "/script.txt") << "start: click Connect\n"
                                        "connected: click Start\n"
                                        "after route 1: screenshot r1\n"
                                        "end: screenshot lost\n";
  // The panel in the background; the board killed as route 1's screenshot appears.
  const std::string panel = "ASAN_OPTIONS=detect_leaks=0 timeout 300 xvfb-run -a -s '-screen 0 1600x1000x24' " + kPanel +
                            " --max-frames 10000 --script " + dir + "/script.txt --out " + dir + "/out --backend serial --port " +
                            dir + "/uno --camera " + dir + "/frames";
  const CommandResult r = RunBash(dir, StartBoard(kMearm, dir, dir + "/uno") + panel + " & P=$!\n" +
                                           "for i in $(seq 3000); do [ -e " + dir + "/out/r1.json ] && break; sleep 0.1; done\n"
                                           "kill $B; wait $B; wait $P; exit 0\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json shot = ReadJson(dir + "/out/lost.json");
  EXPECT_EQ(shot["phase"], "ended: failed") << shot;
  const Json t = ReadJson(dir + "/out/trial/trial.json");
  EXPECT_EQ(t["end"], "failed");
  ASSERT_TRUE(t["error"].is_string()) << t;
  EXPECT_FALSE(t["error"].get<std::string>().empty());
  EXPECT_GE(ReadCsv(dir + "/out/trial/routes.csv").rows.size(), 1u);
  EXPECT_TRUE(shot.contains("trial_end_error")) << shot;
  EXPECT_EQ(shot["trial_end_error"], t["error"]);
}

}  // namespace
}  // namespace mearm::testing
