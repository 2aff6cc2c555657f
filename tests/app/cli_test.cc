// End-to-end tests of the `mearm` executable: output, JSON, files and exit codes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

#include "core/json.h"
#include <opencv2/imgcodecs.hpp>

#include <gtest/gtest.h>

#include "../support/chessboard.h"
#include "../support/virtual_board.h"
#include "../support/csv.h"
#include "../support/run_command.h"

namespace mearm::testing::cli_test {
namespace {

using Json = nlohmann::json;

const std::string kMearm = std::string(MEARM_BINARY_DIR) + "/bin/mearm";
const std::string kSource = MEARM_SOURCE_DIR;

CommandResult Mearm(const std::string& args) { return RunCommand(kMearm + " " + args); }

// A path in the test's own temporary folder.
std::string Tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

void ExpectOneLineError(const CommandResult& r, int code, const std::string& needle) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(r.ErrLines(), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
}

TEST(Cli, HelpListsCommands) {
  const CommandResult r = Mearm("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("fk"), std::string::npos);
  EXPECT_NE(r.out.find("ik"), std::string::npos);
  EXPECT_EQ(Mearm("ik --help").exit_code, 0);
  EXPECT_NE(Mearm("ik --help").out.find("--solver"), std::string::npos);
}

TEST(Cli, FkJsonOfTheInitialPose) {
  const CommandResult r = Mearm("fk 120 93 -132 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_NEAR(j["x_cm"].get<double>(), -20.157, 1e-3);
  EXPECT_NEAR(j["y_cm"].get<double>(), 34.912, 1e-3);
  EXPECT_NEAR(j["z_cm"].get<double>(), 19.946, 1e-3);
  EXPECT_EQ(Json::parse(Mearm("fk 120 93 -132 --json --frames").out)["frames"].size(), 5u);
}

TEST(Cli, IkJsonConvergesAndRoundTripsThroughFk) {
  const CommandResult r = Mearm("ik -10.99 49.70 12.73 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["status"], "converged");
  ASSERT_EQ(j["q_deg"].size(), 3u);
  // The README's quick example, at its precision.
  EXPECT_NEAR(j["q_deg"][0].get<double>(), 102.5, 0.05);
  EXPECT_NEAR(j["q_deg"][1].get<double>(), 55.7, 0.05);
  EXPECT_NEAR(j["q_deg"][2].get<double>(), -103.1, 0.05);
  EXPECT_EQ(j["iterations"], 62);
  EXPECT_NEAR(j["final_error_cm"].get<double>(), 0.0292, 0.00005);
  const CommandResult fk = Mearm("fk " + j["q_deg"][0].dump() + " " + j["q_deg"][1].dump() + " " +
                                 j["q_deg"][2].dump() + " --json");
  const Json p = Json::parse(fk.out);
  EXPECT_NEAR(p["x_cm"].get<double>(), -10.99, 0.032);
  EXPECT_NEAR(p["y_cm"].get<double>(), 49.70, 0.032);
  EXPECT_NEAR(p["z_cm"].get<double>(), 12.73, 0.032);
}

// Table 6's 24 routes, each from where the last ended (the README's
// twin-vs-paper rows): with the stop tolerance set to match the paper's mean
// final error, and with one chosen on other grounds (one camera pixel).
TEST(Cli, IkChainedTable6RoutesGiveTheReadmeFigures) {
  const std::string routes = kSource + "/scenes/table6_routes.csv";
  const CommandResult r = Mearm("ik --batch " + routes + " --chain --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json s = Json::parse(r.out)["summary"];
  EXPECT_EQ(s["targets"], 24);
  EXPECT_EQ(s["converged"], 24);
  EXPECT_NEAR(s["mean_initial_error_cm"].get<double>(), 24.96, 0.005);
  EXPECT_NEAR(s["mean_final_error_cm"].get<double>(), 0.0302, 0.00005);
  EXPECT_EQ(s["iterations_min"], 58);
  EXPECT_EQ(s["iterations_max"], 67);
  EXPECT_NEAR(s["iterations_mean"].get<double>(), 64.2, 0.05);
  const CommandResult pixel = Mearm("ik --batch " + routes + " --chain --tolerance-cm 0.0625 --json");
  ASSERT_EQ(pixel.exit_code, 0) << pixel.err;
  const Json p = Json::parse(pixel.out)["summary"];
  EXPECT_NEAR(p["mean_final_error_cm"].get<double>(), 0.0593, 0.00005);
  EXPECT_EQ(p["iterations_min"], 51);
  EXPECT_EQ(p["iterations_max"], 61);
  EXPECT_NEAR(p["iterations_mean"].get<double>(), 57.7, 0.05);
  ExpectOneLineError(Mearm("ik --batch " + routes + " --tolerance-cm -1"), 2, "--tolerance-cm");
  ExpectOneLineError(Mearm("ik 1 45 12 --chain"), 2, "--chain needs --batch");
}

TEST(Cli, IkSolversAgree) {
  for (const char* solver : {"pdpij", "dls", "analytic"}) {
    const CommandResult r = Mearm(std::string("ik 2.03 48.57 12.73 --json --solver ") + solver);
    ASSERT_EQ(r.exit_code, 0) << solver << ": " << r.err;
    const Json j = Json::parse(r.out);
    EXPECT_NEAR(j["q_deg"][0].get<double>(), 87.6, 0.2) << solver;
    EXPECT_NEAR(j["q_deg"][1].get<double>(), 59.8, 0.2) << solver;
    EXPECT_NEAR(j["q_deg"][2].get<double>(), -109.5, 0.2) << solver;
  }
}

TEST(Cli, IkPathWritesEveryIteration) {
  const std::string path = ::testing::TempDir() + "/ik_path.csv";
  const CommandResult r = Mearm("ik 8.08 46.71 12.73 --from 120 93 -132 --json --path " + path);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const int iterations = Json::parse(r.out)["iterations"];
  const std::string csv = ReadFile(path);
  int lines = 0;
  for (char c : csv) lines += c == '\n';
  EXPECT_EQ(lines, iterations + 2);  // header + iteration 0..N
  EXPECT_EQ(csv.rfind("target,iteration,theta1_deg", 0), 0u);
  EXPECT_NE(csv.find("\n0,0,120.000000,93.000000,-132.000000,39.000000,"), std::string::npos);
}

TEST(Cli, IkBatchOnThePaperTargets) {
  const CommandResult r = Mearm("ik --batch " + kSource + "/scenes/paper12_targets.csv --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  ASSERT_EQ(j["results"].size(), 15u);
  for (const Json& row : j["results"]) EXPECT_EQ(row["status"], "converged") << row.dump();
  EXPECT_EQ(j["results"][0]["name"], "M1");
}

TEST(Cli, UnreachableTargetIsOneLineAndExitOne) {
  const CommandResult far = Mearm("ik 40 60 10 --json");
  ExpectOneLineError(far, 1, "unreachable");
  EXPECT_EQ(Json::parse(far.out)["status"], "unreachable");
  ExpectOneLineError(Mearm("ik 50 40 20"), 1, "outside the workspace box");
  ExpectOneLineError(Mearm("ik 0 25 10"), 1, "theta3");
}

TEST(Cli, BadArgumentsAreOneLineAndExitTwo) {
  ExpectOneLineError(Mearm("ik 1 2"), 2, "mearm ik:");
  ExpectOneLineError(Mearm("fk a b c"), 2, "mearm fk:");
  ExpectOneLineError(Mearm("ik 0 40 20 --solver newton"), 2, "newton");
  ExpectOneLineError(Mearm("ik 0 40 20 --from 170 93 -132"), 2, "start pose");
  ExpectOneLineError(Mearm("--config /nonexistent.yaml fk 1 2 3"), 2, "/nonexistent.yaml");
  ExpectOneLineError(Mearm("ik --batch /nonexistent.csv"), 2, "/nonexistent.csv");
  ExpectOneLineError(Mearm("ik 0 40 20 --path /nonexistent/dir/p.csv"), 2, "/nonexistent/dir/p.csv");
  ExpectOneLineError(Mearm("frobnicate"), 2, "frobnicate");
  ExpectOneLineError(Mearm(""), 2, "mearm");
}

TEST(Cli, BadConfigFileNamesTheField) {
  const std::string path = ::testing::TempDir() + "/bad_arm.yaml";
  std::ofstream(path) << "ik:\n  kp: fast\n";
  ExpectOneLineError(Mearm("--config " + path + " ik 0 40 20"), 2, "ik.kp");
}

TEST(Cli, BadBatchRowNamesTheLine) {
  const std::string path = ::testing::TempDir() + "/bad_targets.csv";
  std::ofstream(path) << "name,x_cm,y_cm,z_cm\nA,0,40,20\nB,0,forty,20\n";
  ExpectOneLineError(Mearm("ik --batch " + path), 2, "bad_targets.csv:3");
}

// Inputs the hardening wave found accepted, unclear or blamed on the wrong
// file: each is now one line naming the file and field (or the option), exit 2.
TEST(Cli, HostileInputsNameTheirFileFieldOrOption) {
  const std::string dir = Tmp("hostile");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir + "/" + name) << text;
    return dir + "/" + name;
  };
  const std::string frame = dir + "/frame.png";
  ASSERT_EQ(Mearm("render --out " + frame).exit_code, 0);
  const std::string arm = ReadFile(kSource + "/models/mearm/arm.yaml");
  auto arm_with = [&](const std::string& from, const std::string& to) {
    std::string text = arm;
    text.replace(text.find(from), from.size(), to);
    return write("arm.yaml", text);
  };
  const std::string camera = "width_px: 640\nheight_px: 480\nfx_px: 831.5\nfy_px: 831.5\ncx_px: 319.5\ncy_px: 239.5\n";
  ExpectOneLineError(Mearm("--config " + arm_with("{a_cm: 22.3,", "{a_cm: -22.3,") + " fk 120 93 -132"), 2, "dh[1].a_cm");
  ExpectOneLineError(Mearm("--config " + arm_with("  kd: 0.01 ", "  kp: 0.2\n  kd: 0.01 ") + " fk 120 93 -132"), 2,
                     "ik.kp: given twice");
  ExpectOneLineError(Mearm("--config " + write("empty.yaml", "") + " fk 120 93 -132"), 2, "empty.yaml: is empty");
  ExpectOneLineError(Mearm("render --layout " + write("x.json", "{\"objects\": [{\"color\": \"red\", \"x_cm\": 1e309, "
                                                                   "\"y_cm\": 45}]}") + " --out " + dir + "/f.png"),
                     2, "x.json:1: x_cm: 1e309 is past a double's range");
  ExpectOneLineError(Mearm("detect " + frame + " --truth " + write("t.json", "{\"objects\": [{\"color\": \"teal\", "
                                                                             "\"x_cm\": 1, \"y_cm\": 45}]}")),
                     2, "objects[0].color \"teal\"");
  ExpectOneLineError(Mearm("detect " + frame + " --profile " +
                           write("p.yaml", "name: my\nroi_px: [10000, 10000, 10, 10]\nclasses:\n  - {name: red, hue_deg: [[0, 18]]}\n")),
                     2, "roi_px [10000, 10000, 10, 10] reaches outside the 640x480 frame");
  ExpectOneLineError(Mearm("detect " + frame + " --calibration " +
                           write("c.yaml", camera + "position_cm: [-0.5, 44, -52]\nlook_down: true\n")),
                     2, "c.yaml:7: position_cm: z = -52");
  ExpectOneLineError(Mearm("detect " + frame + " --calibration " +
                           write("c2.yaml", camera + "position_cm: [-0.5, 44, 52]\nlook_down: true\n"
                                                     "rotation_B_C: [[1, 0, 0], [0, -1, 0], [0, 0, -1]]\n")),
                     2, "rotation_B_C: and look_down both");
  ExpectOneLineError(Mearm("detect " + frame + " --object-height-cm 60"), 2, "--object-height-cm");
  ExpectOneLineError(Mearm("render --pose 0 0 0 --out " + dir + "/f.png"), 2, "--pose");
  ExpectOneLineError(Mearm("ik 8 46 12.73 --from 0 0 0"), 2, "ik: --from");
  ExpectOneLineError(Mearm("ik 8 46 12.73 --from 120 -inf -132"), 2, "--from: '-inf' is not a finite number");
  ExpectOneLineError(Mearm("ik 8 46 12.73 --tolerance-cm 0"), 2, "--tolerance-cm");
  ExpectOneLineError(Mearm("ik 8 46 12.73 --solver ''"), 2, "--solver: an empty value");
  ExpectOneLineError(Mearm("ik --batch " + write("b.csv", "name,x_cm,y_cm,z_cm\nM1,nan,49.7,12.73\n")), 2, "b.csv:2: x_cm");
  std::string errors = ReadFile(kSource + "/models/mearm/errors.yaml");
  errors.replace(errors.find("servo_profile: nominal"), 22, "servo_profile: turbo");
  const std::string errors_path = write("errors.yaml", errors);
  ExpectOneLineError(Mearm("sort --scene paper12 --out " + dir + "/s --errors-file " + errors_path), 2,
                     errors_path + ": profiles.nominal.servo_profile: 'turbo'");
  const std::string calibration = write("c_ok.yaml", camera + "position_cm: [-0.5, 44, 52]\nlook_down: true\n");
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/null --camera " + frame + " --calibration " + calibration +
                           " --out " + dir + "/s"),
                     2,
                     "--port: /dev/null: a device that is not a serial port");
  EXPECT_FALSE(std::filesystem::exists(dir + "/s"));
  // What a command prints must reach its reader: a full disk behind stdout is a failed run.
  ExpectOneLineError(RunCommand("sh -c '" + kMearm + " fk 120 93 -132 --json > /dev/full'"), 1,
                     "cannot write to standard output: No space left on device");
}

}  // namespace
}  // namespace mearm::testing::cli_test

namespace mearm::testing::cli_test {
namespace {

TEST(CliVision, RenderThenDetectPaper12) {
  const std::string frame = ::testing::TempDir() + "/paper12.png";
  const std::string truth = ::testing::TempDir() + "/paper12_truth.json";
  const CommandResult r = Mearm("render --scene paper12 --out " + frame + " --truth " + truth);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const CommandResult d = Mearm("detect " + frame + " --json --overlay " + ::testing::TempDir() + "/overlay.png");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  const Json j = Json::parse(d.out);
  ASSERT_EQ(j["objects"].size(), 12u);
  const Json t = Json::parse(ReadFile(truth));
  for (const Json& o : j["objects"]) {
    double best = 1e9;
    for (const Json& g : t["objects"]) {
      if (g["color"] != o["color"]) continue;
      best = std::min(best, std::hypot(g["x_cm"].get<double>() - o["x_cm"].get<double>(),
                                       g["y_cm"].get<double>() - o["y_cm"].get<double>()));
    }
    EXPECT_LT(best, 0.2) << o.dump();
    EXPECT_GT(o["area_px"].get<int>(), 700);
  }
  EXPECT_FALSE(ReadFile(::testing::TempDir() + "/overlay.png").empty());
}

TEST(CliVision, RenderALayoutFile) {
  const std::string layout = ::testing::TempDir() + "/one.json";
  std::ofstream(layout) << R"({"objects": [{"color": "blue", "x_cm": 2, "y_cm": 45}]})";
  const std::string frame = ::testing::TempDir() + "/one.png";
  ASSERT_EQ(Mearm("render --layout " + layout + " --out " + frame).exit_code, 0);
  const Json j = Json::parse(Mearm("detect " + frame + " --json").out);
  ASSERT_EQ(j["objects"].size(), 1u);
  EXPECT_EQ(j["objects"][0]["color"], "blue");
  EXPECT_NEAR(j["objects"][0]["x_cm"].get<double>(), 2.0, 0.2);
  EXPECT_NEAR(j["objects"][0]["y_cm"].get<double>(), 45.0, 0.2);
  // The paper's linear mapping, exact only at the table plane, is close.
  const Json lin = Json::parse(Mearm("detect " + frame + " --json --mapping linear").out);
  EXPECT_NEAR(lin["objects"][0]["x_cm"].get<double>(), 2.0, 0.5);
}

TEST(CliVision, BadInputIsOneLineAndExitTwo) {
  ExpectOneLineError(Mearm("detect /nonexistent.png"), 2, "/nonexistent.png: no such image file");
  const std::string junk = ::testing::TempDir() + "/junk.png";
  std::ofstream(junk) << "not an image";
  ExpectOneLineError(Mearm("detect " + junk), 2, "junk.png: cannot read the image");
  ExpectOneLineError(Mearm("render --scene nowhere --out " + Tmp("x.png")), 2, "nowhere.xml: no such scene file");
  const std::string bad = ::testing::TempDir() + "/bad_layout.json";
  std::ofstream(bad) << R"({"objects": [{"color": "purple", "x_cm": 0, "y_cm": 40}]})";
  ExpectOneLineError(Mearm("render --layout " + bad + " --out " + Tmp("x.png")), 2, "bad_layout.json: objects[0].color");
  ExpectOneLineError(Mearm("render --out /nonexistent/dir/x.png"), 2, "/nonexistent/dir/x.png");
  ExpectOneLineError(Mearm("detect " + junk + " --profile sparkly"), 2, "");
  const std::string broken = ::testing::TempDir() + "/broken.xml";
  std::ofstream(broken) << "<mujoco><worldbody><geom size=\"x\"/></worldbody></mujoco>";
  ExpectOneLineError(Mearm("render --scene " + broken + " --out " + Tmp("x.png")), 2, "broken.xml");
}

}  // namespace
}  // namespace mearm::testing::cli_test

namespace mearm::testing::cli_test {
namespace {

// The README's vision figures: detections against the render's ground truth
// through the twin's camera model, and through the paper's linear mapping of
// Table 5 (exact at one plane only).
TEST(CliDetect, ThePaper12FrameAgainstItsTruthGivesTheReadmeFigures) {
  const std::string dir = ::testing::TempDir() + "/detect_truth";
  std::filesystem::create_directories(dir);
  ASSERT_EQ(Mearm("render --scene paper12 --out " + dir + "/p12.png --truth " + dir + "/p12.json").exit_code, 0);
  const Json pinhole = Json::parse(Mearm("detect " + dir + "/p12.png --json --truth " + dir + "/p12.json").out)["truth"];
  EXPECT_EQ(pinhole["matched"], 12);
  EXPECT_EQ(pinhole["missed"], 0);
  EXPECT_LT(pinhole["worst_error_cm"].get<double>(), 0.03);
  const Json linear =
      Json::parse(Mearm("detect " + dir + "/p12.png --json --mapping linear --truth " + dir + "/p12.json").out)["truth"];
  EXPECT_EQ(linear["matched"], 12);
  EXPECT_NEAR(linear["worst_error_cm"].get<double>(), 0.17, 0.005);
  EXPECT_NEAR(linear["rms_error_cm"].get<double>(), 0.12, 0.005);
  std::ofstream(dir + "/bad.json") << R"({"objects": [{"color": "red", "x_cm": "left", "y_cm": 40}]})";
  ExpectOneLineError(Mearm("detect " + dir + "/p12.png --truth " + dir + "/bad.json"), 2, "objects[0].x_cm");
  ExpectOneLineError(Mearm("detect " + dir + "/p12.png --truth " + dir), 2, "cannot read this file");
}

// The window path (GLFW + GLX) renders the same scene as the offscreen one.
TEST(CliView, WindowUnderXvfbShowsThePaper12Scene) {
  if (RunCommand("command -v xvfb-run").exit_code != 0) GTEST_SKIP() << "xvfb-run is not installed";
  const std::string viewer = std::string(MEARM_BINARY_DIR) + "/bin/mearm-view";
  if (RunCommand("test -x " + viewer).exit_code != 0) GTEST_SKIP() << "mearm-view was not built (no GLFW)";
  const std::string shot = ::testing::TempDir() + "/window.png";
  // Mesa's llvmpipe keeps allocations from its JIT-compiled code until exit,
  // where LeakSanitizer cannot attribute them: leak checks off for the viewer.
  const CommandResult r = RunCommand("ASAN_OPTIONS=detect_leaks=0 timeout 120 xvfb-run -a -s '-screen 0 800x600x24' " +
                                     viewer + " --scene paper12 --frames 3 --screenshot " + shot);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(Mearm("detect " + shot + " --json").out);
  EXPECT_EQ(j["objects"].size(), 12u);
}

// The viewer checks a cell as sort and render do, before any window opens.
TEST(CliView, ALayoutOutsideTheAdmittedAreaIsRefusedBeforeTheWindow) {
  const std::string viewer = std::string(MEARM_BINARY_DIR) + "/bin/mearm-view";
  if (RunCommand("test -x " + viewer).exit_code != 0) GTEST_SKIP() << "mearm-view was not built (no GLFW)";
  const std::string layout = ::testing::TempDir() + "/by_the_bins.json";
  std::ofstream(layout) << "{\"objects\": [{\"color\": \"red\", \"x_cm\": -14.0, \"y_cm\": 45.0}]}\n";
  ExpectOneLineError(RunCommand("DISPLAY= WAYLAND_DISPLAY= " + viewer + " --layout " + layout), 2,
                     "objects[0] (obj00_red) at (-14.00, 45.00) cm: its edge 0.20 cm from bin_green's wall");
  ExpectOneLineError(Mearm("render --layout " + layout + " --out " + ::testing::TempDir() + "/bins.png"), 2,
                     "its edge 0.20 cm from bin_green's wall");
  ExpectOneLineError(Mearm("sort --layout " + layout + " --out " + ::testing::TempDir() + "/bins_sort"), 2,
                     "its edge 0.20 cm from bin_green's wall");
  // Allowed on purpose, the viewer names the object and goes on to the display (none here).
  const CommandResult allowed = RunCommand("DISPLAY= WAYLAND_DISPLAY= " + viewer + " --layout " + layout + " --allow-unsortable");
  EXPECT_EQ(allowed.exit_code, 2) << allowed.err;
  EXPECT_EQ(allowed.ErrLines(), 2) << allowed.err;
  EXPECT_NE(allowed.err.find("mearm-view: outside the admitted area: objects[0]"), std::string::npos) << allowed.err;
  EXPECT_NE(allowed.err.find("no display"), std::string::npos) << allowed.err;
}

TEST(CliView, NoDisplayIsOneLineAndExitTwo) {
  const std::string viewer = std::string(MEARM_BINARY_DIR) + "/bin/mearm-view";
  if (RunCommand("test -x " + viewer).exit_code != 0) GTEST_SKIP() << "mearm-view was not built (no GLFW)";
  ExpectOneLineError(RunCommand("DISPLAY= WAYLAND_DISPLAY= " + viewer + " --frames 1"), 2,
                     "no display");
}

}  // namespace
}  // namespace mearm::testing::cli_test

namespace mearm::testing::cli_test {
namespace {

Json SortTrial(const std::string& args, const std::string& out) {
  const CommandResult r = Mearm("sort " + args + " --json --out " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return Json::parse(r.out);
}

std::string WriteOneObjectLayout(const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + ".json";
  std::ofstream(path) << R"({"objects": [{"color": "red", "x_cm": 0.0, "y_cm": 45.0}]})";
  return path;
}

// A camera calibration 3.5 cm off across the jaws: every pick comes down beside
// the object (the open pads reach 1.9 cm from the grip point, the object
// starts at 2.5 cm) and closes on nothing; the run says so, tries three times,
// skips it. (1–1.5 cm off, the pads land on the object and push it away or
// into the grip: tests/sim/grasp_capture_test.cc.)
TEST(CliSort, AMissedPickIsReportedAndSkippedAfterThreeTries) {
  const std::string calib = ::testing::TempDir() + "/camera_off_3_5cm.yaml";
  std::ofstream(calib) << (
            "width_px: 640\nheight_px: 480\nfx_px: 831.45\nfy_px: 831.45\ncx_px: 319.5\ncy_px: 239.5\n"
            "position_cm: [3.0, 44, 52]\nlook_down: true\n");  // 3.5 cm off in x, beside the open jaws
  const std::string out = ::testing::TempDir() + "/sort_missed";
  const CommandResult r = Mearm("sort --layout " + WriteOneObjectLayout("one_red") + " --calibration " + calib +
                                " --json --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.err;  // an object left unsorted
  EXPECT_NE(r.err.find("object 0: not picked"), std::string::npos) << r.err;
  const Json t = Json::parse(r.out);
  EXPECT_EQ(t["picked"], 0);
  EXPECT_EQ(t["placed"], 0);
  ASSERT_EQ(t["skipped"].size(), 1u);
  EXPECT_NE(t["skipped"][0]["reason"].get<std::string>().find("3 picks"), std::string::npos) << t.dump();
  EXPECT_LT(t["final_objects"][0]["z_cm"].get<double>(), 1.2);  // still on the table (the pads may nudge it)
  const std::string csv = ReadFile(out + "/routes.csv");
  EXPECT_NE(csv.find(",pick,3.50"), std::string::npos) << csv;  // target x 3.5 cm beside the object ...
  EXPECT_NE(csv.find(",45.0"), std::string::npos) << csv;      // ... at its y
  EXPECT_EQ(csv.find(",1,obj"), std::string::npos) << csv;     // no route succeeded
}

// `mearm calibrate` moves one joint through angles; under hil the twin's joint
// follows the firmware's pulses to the angle commanded.
TEST(CliCalibrate, MovesOneJointAndTheTwinFollowsThePulses) {
  const std::string csv = ::testing::TempDir() + "/calibrate.csv";
  const CommandResult r = Mearm("calibrate --joint elbow --from -130 --to -70 --step 30 --dwell 0.6 --out " + csv);
  if (r.exit_code == 2 && r.err.find("not in this build") != std::string::npos) GTEST_SKIP() << r.err;
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(ReadFile(csv));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "joint,command_deg,pulse_us,applied_deg,measured_deg");
  int rows = 0;
  while (std::getline(in, line)) {
    double cmd = 0, us = 0, applied = 0, measured = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "elbow,%lf,%lf,%lf,%lf", &cmd, &us, &applied, &measured), 4) << line;
    EXPECT_NEAR(us, 1500 + 10 * (cmd + 90), 0.5);  // the shipped table: −90° at 1500 µs, 10 µs a degree
    EXPECT_NEAR(measured, cmd, 0.6) << line;       // the twin's elbow, moved by the measured pulses
    ++rows;
  }
  EXPECT_EQ(rows, 3);
  ExpectOneLineError(Mearm("calibrate --joint wrist"), 2, "--joint 'wrist'");
  ExpectOneLineError(Mearm("calibrate --backend serial"), 2, "needs --port");
}

TEST(CliSort, VideoIsAnMp4OfTheTrial) {
  const std::string out = ::testing::TempDir() + "/sort_video";
  const Json t = SortTrial("--layout " + WriteOneObjectLayout("one_red_video") + " --video " + out + "/trial.mp4", out);
  EXPECT_EQ(t["placed"], 1);
  const double sim_s = t["sim_s"].get<double>();
  EXPECT_NEAR(t["video_frames"].get<double>(), 10.0 * sim_s, 2.0);  // 10 frames per simulated second
  const std::string mp4 = ReadFile(out + "/trial.mp4");
  ASSERT_GT(mp4.size(), 10000u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");  // an ISO-BMFF (MP4) file
  ExpectOneLineError(Mearm("sort --layout " + WriteOneObjectLayout("one_red_v2") + " --video " + Tmp("x.mp4") + " --video-camera nope"),
                     2, "video camera 'nope'");
}


// --per-color N: a random layout of N objects of each colour (4: the paper's
// 12), the count named in the scene; outside 1..30 one line, exit 2.
TEST(CliSort, ARandomLayoutDrawsPerColorObjectsOfEachColour) {
  const Json t = SortTrial("--scene random --seed 7 --per-color 1", Tmp("sort_per_color"));
  EXPECT_EQ(t["objects"], 3);
  EXPECT_EQ(t["scene"], "random(seed 7), 1 of each colour");
  for (const char* colour : {"red", "green", "blue"}) EXPECT_EQ(t["per_color"][colour]["picked"], 1) << colour;
  ExpectOneLineError(Mearm("sort --scene random --per-color 0 --out " + Tmp("x")), 2, "per_color: 0 must be 1..30");
  ExpectOneLineError(Mearm("render --scene random --per-color 31 --out " + Tmp("x.png")), 2, "per_color: 31 must be 1..30");
}

TEST(CliSort, UnknownBackendIsOneLineAndExitTwo) {
  ExpectOneLineError(Mearm("sort --backend uno --out " + Tmp("x")), 2, "--backend 'uno': sim, hil or serial");
  ExpectOneLineError(Mearm("sort --servo-profile fast --out " + Tmp("x")), 2, "profiles.fast: no such entry (have: nominal, arduino, paper, sourced)");
}

}  // namespace
}  // namespace mearm::testing::cli_test

namespace mearm::testing::cli_test {
namespace {

CommandResult MonteCarlo(const std::string& args) { return Mearm("montecarlo " + args); }

// trials.csv records each trial's seed; `mearm sort --scene random --seed it
// --errors paper` replays that trial, errors and all, route for route (with
// the campaign's --per-color: here 2 of each colour).
TEST(CliMonteCarlo, SortReplaysACampaignTrialFromItsSeed) {
  const std::string mc = ::testing::TempDir() + "/mc_replay", one = ::testing::TempDir() + "/mc_replay_sort";
  RunCommand("rm -rf " + mc + " " + one);
  ASSERT_EQ(MonteCarlo("--trials 1 --seed 3 --per-color 2 --out " + mc).exit_code, 0);
  std::istringstream trials(ReadFile(mc + "/trials.csv"));
  std::string header, line;
  std::getline(trials, header);
  std::getline(trials, line);
  const std::string seed = line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
  const CommandResult r = Mearm("sort --scene random --seed " + seed + " --per-color 2 --errors paper --out " + one);
  ASSERT_LE(r.exit_code, 1) << r.err;  // 1: an object left unsorted, which the errors may cause
  EXPECT_EQ(ReadFile(one + "/routes.csv"), ReadFile(mc + "/routes.csv"));
  EXPECT_EQ(Json::parse(ReadFile(one + "/trial.json"))["errors"], "paper");
}

// A campaign stopped with its journals torn — trial 2's trials.csv line not
// written, half its routes and a torn row in routes.csv.partial, a worker's
// temporary file left — resumes to the same files as an uninterrupted one,
// and only with the configuration it began with, checked by content.
TEST(CliMonteCarlo, AStoppedCampaignResumedEqualsAnUninterruptedOne) {
  const std::string whole = Tmp("mc_whole"), cut = Tmp("mc_cut"), errors = Tmp("mc_errors.yaml");
  RunCommand("rm -rf " + whole + " " + cut + " && cp " + kSource + "/models/mearm/errors.yaml " + errors);
  const std::string config = "--trials 3 --seed 4 --per-color 1 --errors-file " + errors;
  ASSERT_EQ(MonteCarlo(config + " --jobs 2 --out " + whole).exit_code, 0);
  std::filesystem::create_directories(cut + "/.workers");
  std::filesystem::copy_file(whole + "/campaign.json", cut + "/campaign.json.partial");
  const std::string trials = ReadFile(whole + "/trials.csv"), routes = ReadFile(whole + "/routes.csv");
  std::ofstream(cut + "/trials.csv.partial") << trials.substr(0, trials.rfind('\n', trials.size() - 2) + 1);
  std::ofstream(cut + "/routes.csv.partial") << routes.substr(0, routes.find("\n2,") + 1)
                                             << routes.substr(routes.find("\n2,") + 1, 300) << "\n2,0,red,pick,1.0,2";
  std::ofstream(cut + "/.workers/.trial_000002.csv.tmp-1") << "junk";
  ExpectOneLineError(MonteCarlo(config + " --out " + cut), 2, "--resume");
  ExpectOneLineError(MonteCarlo("--trials 3 --seed 5 --per-color 1 --errors-file " + errors + " --resume --out " + cut), 2, "--seed");
  ExpectOneLineError(MonteCarlo("--trials 3 --seed 4 --errors-file " + errors + " --resume --out " + cut), 2, "--per-color");
  std::ofstream(errors, std::ios::app) << "# edited in place\n";
  ExpectOneLineError(MonteCarlo(config + " --resume --out " + cut), 2, "errors file's content");
  RunCommand("cp " + kSource + "/models/mearm/errors.yaml " + errors);
  const CommandResult resumed = MonteCarlo(config + " --resume --out " + cut);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming at trial 2"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.err.find("dropped a torn last line"), std::string::npos) << resumed.err;
  EXPECT_EQ(ReadFile(cut + "/routes.csv"), routes);
  EXPECT_EQ(ReadFile(cut + "/trials.csv"), trials);
  EXPECT_FALSE(std::filesystem::exists(cut + "/trials.csv.partial"));
  EXPECT_FALSE(std::filesystem::exists(cut + "/.workers"));

  // The 3-trial campaign's report names every plot, and gnuplot drew each.
  const char* plots[] = {"error_pdf", "success_vs_error", "error_vs_iteration", "ee_trajectory_3d", "joint_angles"};
  auto expect_report = [&](const std::string& dir) {
    const std::string html = ReadFile(dir + "/report.html");
    EXPECT_NE(html.find("Table 8"), std::string::npos);
    EXPECT_NE(html.find("0.62397"), std::string::npos);  // the paper's mean xyz error, side by side
    for (const char* p : plots) {
      EXPECT_NE(html.find(std::string("plots/") + p + ".png"), std::string::npos) << p;
      EXPECT_EQ(ReadFile(dir + "/plots/" + p + ".png").substr(1, 3), "PNG") << p;
    }
  };
  expect_report(cut);
  // `mearm report` rebuilds it from the CSVs alone.
  RunCommand("rm -rf " + cut + "/plots " + cut + "/report.html " + cut + "/summary.json");
  const CommandResult report = Mearm("report " + cut);
  ASSERT_EQ(report.exit_code, 0) << report.err;
  expect_report(cut);
  EXPECT_EQ(Json::parse(ReadFile(cut + "/summary.json"))["trials"], 3);
  ExpectOneLineError(Mearm("report " + ::testing::TempDir() + "/no_such_campaign"), 2, "campaign.json");
}

// Every number option and argument of every command, read from its --help:
// NaN, ±inf, past a double's range, negative seeds, past an integer's range —
// each refused in one line naming it, exit 2, before anything runs.
TEST(Cli, EveryNumberOptionRefusesNonFiniteAndOutOfRangeValues) {
  const std::regex number(R"(^\s+(--[a-z-]+|[a-z]+) (FLOAT|UINT|INT)( x (\d))?)");
  const std::map<std::string, std::vector<std::string>> bad = {
      {"FLOAT", {"nan", "-inf", "1e309"}},
      {"UINT", {"-1", "18446744073709551616"}},
      {"INT", {"nan", "99999999999999999999"}}};
  int checked = 0;
  for (const char* cmd : {"fk", "ik", "render", "detect", "sort", "montecarlo", "calibrate", "calibrate-camera", "board",
                          "calibrate-errors"}) {
    std::istringstream help(Mearm(std::string(cmd) + " --help").out);
    for (std::string line; std::getline(help, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, number)) continue;
      const std::string name = m[1], type = m[2];
      const int arity = m[4].matched ? std::stoi(m[4]) : 1;
      for (const std::string& value : bad.at(type)) {
        const bool option = name.rfind("--", 0) == 0;
        std::string args = option ? name : "--";
        if (option && arity == 1) args += "=" + value;
        for (int k = 0; option ? (arity > 1 && k < arity) : k < arity; ++k) args += " " + value;
        const CommandResult r = Mearm(std::string(cmd) + " " + args);
        EXPECT_EQ(r.exit_code, 2) << cmd << " " << args << ": " << r.err;
        EXPECT_EQ(r.ErrLines(), 1) << cmd << " " << args << ": " << r.err;
        EXPECT_NE(r.err.find(name), std::string::npos) << cmd << " " << args << ": " << r.err;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 40);
}

TEST(CliMonteCarlo, BadArgumentsAreOneLineAndExitTwo) {
  ExpectOneLineError(MonteCarlo("--trials 0 --out " + Tmp("mc_bad")), 2, "--trials");
  ExpectOneLineError(MonteCarlo("--jobs 0 --out " + Tmp("mc_bad")), 2, "--jobs");
  ExpectOneLineError(MonteCarlo("--per-color 0 --out " + Tmp("mc_bad")), 2, "--per-color 0 must be 1..30");
  ExpectOneLineError(MonteCarlo("--per-color 31 --out " + Tmp("mc_bad")), 2, "--per-color 31 must be 1..30");
  ExpectOneLineError(MonteCarlo("--profile sloppy --out " + Tmp("mc_bad")), 2, "profiles.sloppy");
}

}  // namespace
}  // namespace mearm::testing::cli_test

// The real-hardware path without hardware: `mearm board` (the firmware in
// simavr on the wall clock, its UART on a pty) stands in for the Uno, and
// frames the twin recorded stand in for the USB camera.
namespace mearm::testing::cli_test {
namespace {

CommandResult WithBoard(const std::string& link, const std::string& command) {
  return testing::WithBoard(kMearm, link, command);
}

// Runs `sort` on a board and, as its first route's line comes out (read
// line by line from a FIFO), runs `act` ("kill -INT $S", "kill $B").
CommandResult SortActingAtTheFirstRoute(const std::string& dir, const std::string& sort_args, const std::string& act) {
  const std::string link = dir + "/uno";
  return RunBash(dir, StartBoard(kMearm, dir, link) + "mkfifo " + dir + "/sort.out; " + kMearm + " sort --backend serial --port " +
                          link + " " + sort_args + " > " + dir + "/sort.out 2> " + dir + "/sort.err & S=$!\n" +
                          "exec 4<" + dir + "/sort.out\nwhile read -r line <&4; do echo \"$line\"; case \"$line\" in "
                          "*\"object  0\"*) " + act + "; break;; esac; done\ncat <&4\nwait $S; rc=$?\ncat " + dir +
                          "/sort.err >&2\nkill $B 2>/dev/null; wait $B 2>/dev/null; exit $rc\n");
}

// The virtual board needs the firmware and simavr, an optional feature
// (README): a build without them skips; any other failure of `mearm board`
// fails the test.
#define REQUIRE_BOARD()                                                                       \
  do {                                                                                        \
    const CommandResult board = Mearm("board --seconds 0.01");                                \
    if (board.exit_code == 2 && board.err.find("not in this build") != std::string::npos) {   \
      GTEST_SKIP() << board.err;                                                              \
    }                                                                                         \
    ASSERT_EQ(board.exit_code, 0) << "mearm board failed: " << board.err;                     \
  } while (false)

// Two objects sorted by the twin, every frame its controller saw recorded.
std::string RecordTrial(const std::string& name, const std::string& objects) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string layout = dir + "/layout.json";
  std::ofstream(layout) << R"({"objects": [)" << objects << "]}";
  const CommandResult r = Mearm("sort --layout " + layout + " --record-frames " + dir + "/frames --out " + dir + "/sim");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return dir;
}

std::string RecordTwoObjectTrial(const std::string& name) {
  return RecordTrial(name, R"({"color": "red", "x_cm": -4, "y_cm": 45}, {"color": "blue", "x_cm": 5, "y_cm": 50})");
}

// The whole real-hardware path as a user runs it: the files and the video.
// (Its behaviour, on two objects, in tests/trial/serial_trial_test.cc.)
TEST(CliSortSerial, RecordedFramesAreSortedThroughTheSerialBackendOnAVirtualBoard) {
  REQUIRE_BOARD();
  const std::string dir = RecordTrial("serial_replay", R"({"color": "green", "x_cm": 2, "y_cm": 47})");
  const std::string link = dir + "/uno";
  const CommandResult r = WithBoard(link, kMearm + " sort --backend serial --port " + link + " --camera " + dir +
                                              "/frames --json --out " + dir + "/hw --video " + dir + "/mirror.mp4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json t = Json::parse(r.out);
  EXPECT_EQ(t["backend"], "serial");
  EXPECT_EQ(t["board"]["protocol"], 1);
  EXPECT_EQ(t["seen_first"], 1);
  EXPECT_EQ(t["picks"], 1);
  EXPECT_EQ(t["cleared"], 1);  // the next frame shows the object gone
  EXPECT_EQ(t["left_on_table"], 0);
  EXPECT_EQ(t["routes"], 2);
  EXPECT_EQ(t["frames"], 2);
  EXPECT_EQ(t["replayed"], 2);
  EXPECT_EQ(t["replay_repeats"], 0);
  EXPECT_EQ(t["interrupted"], false);
  EXPECT_EQ(t["link"]["nacks"], 0);
  EXPECT_EQ(t["link"]["board_crc_errors"], 0);
  // The same frames, the same detections: the same pick target as the twin's trial.
  const Csv sim = ReadCsv(dir + "/sim/routes.csv"), hw = ReadCsv(dir + "/hw/routes.csv");
  ASSERT_EQ(hw.rows.size(), 2u);
  EXPECT_EQ(hw.Str(0, "step"), "pick");
  EXPECT_NEAR(hw.Num(0, "target_x_cm"), sim.Num(0, "target_x_cm"), 1e-3);
  EXPECT_NEAR(hw.Num(0, "target_y_cm"), sim.Num(0, "target_y_cm"), 1e-3);
  EXPECT_EQ(hw.Str(0, "cleared"), "1");
  EXPECT_EQ(hw.Str(1, "cleared"), "");  // a place
  const Csv mirror = ReadCsv(dir + "/hw/mirror.csv");
  EXPECT_EQ(static_cast<int>(mirror.rows.size()), t["mirror_states"].get<int>());
  EXPECT_GT(mirror.rows.size(), 100u);  // a STATE every 100 ms through a ~15 s trial
  // The mirror, rendered at --video-fps (10) over the STATEs' span.
  const double span_s = mirror.Num(mirror.rows.size() - 1, "time_s") - mirror.Num(0, "time_s");
  EXPECT_NEAR(t["video_frames"].get<double>(), 10.0 * span_s + 1, 1.5);
  EXPECT_EQ(t["mirror_scene"], "empty cell");
  EXPECT_GT(std::filesystem::file_size(dir + "/mirror.mp4"), 10000u);
}

// Ctrl-C sends ESTOP: exit 1 and the line that says so (the behaviour itself:
// tests/trial/serial_trial_test.cc).
TEST(CliSortSerial, CtrlCSendsEmergencyStop) {
  REQUIRE_BOARD();
  const std::string dir = RecordTwoObjectTrial("serial_estop");
  const CommandResult r = SortActingAtTheFirstRoute(dir, "--camera " + dir + "/frames --out " + dir + "/hw", "kill -INT $S");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("interrupted: ESTOP sent"), std::string::npos) << r.out;
  EXPECT_EQ(Json::parse(ReadFile(dir + "/hw/trial.json"))["interrupted"], true);
}

// The board unplugged mid-trial: one line says so, exit 1, the routes so far kept.
TEST(CliSortSerial, ABoardLostMidTrialIsNamedAndTheTrialSoFarKept) {
  REQUIRE_BOARD();
  const std::string dir = RecordTwoObjectTrial("serial_unplugged");
  const CommandResult r = SortActingAtTheFirstRoute(dir, "--camera " + dir + "/frames --out " + dir + "/hw", "kill $B");
  ExpectOneLineError(r, 1, "(the trial so far: ");
  EXPECT_GE(ReadCsv(dir + "/hw/routes.csv").rows.size(), 1u);
}

// `mearm calibrate --backend serial` on the virtual board: the board's STATE
// reports each commanded pulse as applied once the slew has caught up.
TEST(CliSortSerial, CalibrateMovesOneJointOfTheBoard) {
  REQUIRE_BOARD();
  const std::string dir = ::testing::TempDir() + "/calibrate_serial";
  std::filesystem::create_directories(dir);
  const CommandResult r = WithBoard(dir + "/uno", kMearm + " calibrate --backend serial --port " + dir +
                                                      "/uno --joint base --from 60 --to 120 --step 30 --dwell 0.5 --out " +
                                                      dir + "/base.csv");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = ReadCsv(dir + "/base.csv");
  ASSERT_EQ(csv.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const double cmd = 60 + 30.0 * static_cast<double>(i);
    EXPECT_EQ(csv.Num(i, "command_deg"), cmd);
    EXPECT_NEAR(csv.Num(i, "pulse_us"), 1500 + 10 * (cmd - 90), 0.5);
    EXPECT_NEAR(csv.Num(i, "measured_deg"), cmd, 0.05);  // from the board's STATE
  }
}

TEST(CliSortSerial, MissingPortCameraAndCalibrationAreNamed) {
  ExpectOneLineError(Mearm("sort --backend serial --camera 0"), 2, "--port: backend serial needs the board's port");
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyACM0"), 2, "--camera: backend serial needs a camera");
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyACM0 --camera 0 --arm-seed 7"), 2,
                     "--arm-seed: draws the twin's arm: the real arm is its own");
  ExpectOneLineError(Mearm("sort --arm-seed -3"), 2, "--arm-seed");
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyNOPE9 --camera 0"), 2, "needs a calibration file");
  const std::string cam = ::testing::TempDir() + "/serial_cam.yaml";
  std::ofstream(cam) << "width_px: 640\nheight_px: 480\nfx_px: 831.5\nfy_px: 831.5\ncx_px: 319.5\ncy_px: 239.5\n"
                        "position_cm: [-0.5, 44, 52]\nlook_down: true\n";
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyNOPE9 --camera 93 --calibration " + cam), 2,
                     "/dev/video93: no such device");
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyNOPE9 --camera /nonexistent/frames --calibration " + cam),
                     2, "/nonexistent/frames: no such file or folder");
  // A 320x240 recording for a 640x480 calibration.
  const std::string small = ::testing::TempDir() + "/serial_small";
  std::filesystem::create_directories(small);
  {
    std::ofstream ppm(small + "/frame_0000.ppm", std::ios::binary);
    ppm << "P6\n320 240\n255\n" << std::string(320 * 240 * 3, '\x60');
  }
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyNOPE9 --camera " + small + " --calibration " + cam), 2,
                     "frames are 320x240, the camera calibration is for 640x480");
  const std::string one = ::testing::TempDir() + "/serial_one";
  std::filesystem::create_directories(one);
  ASSERT_EQ(Mearm("render --out " + one + "/frame_0000.png").exit_code, 0);
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyNOPE9 --camera " + one + " --calibration " + cam), 2,
                     "/dev/ttyNOPE9: no such device");
  ExpectOneLineError(Mearm("sort --backend serial --port " + one + " --camera " + one + " --calibration " + cam), 2,
                     "not a serial device");
  ExpectOneLineError(Mearm("sort --backend serial --port /dev/ttyNOPE9 --camera " + one + " --calibration " + cam +
                           " --record-frames " + one),
                     2, "is the folder the camera replays");
  EXPECT_TRUE(std::filesystem::exists(one + "/frame_0000.png"));  // nothing lost
  ExpectOneLineError(Mearm("sort --camera 0"), 2, "--camera: is for backend serial");
  ExpectOneLineError(Mearm("sort --backend serial --port x --camera 0 --errors paper"), 2, "--errors");
  // Options a backend cannot use are refused, not ignored.
  ExpectOneLineError(Mearm("sort --backend serial --port x --camera 0 --servo-profile paper"), 2,
                     "--servos and --servo-profile: the servo model is the twin's");
  ExpectOneLineError(Mearm("sort --backend serial --port x --camera 0 --no-sleep"), 2, "--no-sleep: is the twin's physics");
  ExpectOneLineError(Mearm("sort --backend serial --port x --camera 0 --firmware fw.elf"), 2, "--firmware: is for backend hil");
  ExpectOneLineError(Mearm("sort --firmware fw.elf --out " + Tmp("x")), 2, "--firmware: is for backend hil");
  ExpectOneLineError(Mearm("sort --servo-calibration s.yaml --out " + Tmp("x")), 2, "--servo-calibration: is for backends");
  ExpectOneLineError(Mearm("sort --video-fps 0 --video " + Tmp("v.mp4") + " --out " + Tmp("x")), 2, "--video-fps");
}

}  // namespace
}  // namespace mearm::testing::cli_test

namespace mearm::testing::cli_test {
namespace {

// The pose of the twin's overhead camera, recovered from a rendered frame of
// paper12 and a guess 4 cm off, as a user would with their own camera.
TEST(CliCalibrateCamera, ThePoseOfTheOverheadCameraIsFoundFromAFrameOfPaper12) {
  const std::string dir = ::testing::TempDir() + "/calibrate_camera";
  std::filesystem::create_directories(dir);
  ASSERT_EQ(Mearm("render --scene paper12 --out " + dir + "/table.png").exit_code, 0);
  std::ofstream(dir + "/guess.yaml") << "width_px: 640\nheight_px: 480\nfx_px: 831.5\nfy_px: 831.5\ncx_px: 319.5\n"
                                        "cy_px: 239.5\nposition_cm: [2.5, 41.0, 54]\nlook_down: true\n";
  const CommandResult r = Mearm("calibrate-camera --camera " + dir + "/table.png --guess " + dir +
                                "/guess.yaml --json --out " + dir + "/camera.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["pose"]["matched"], 12);
  // scenes/table.xml's camera is at (-0.5, 44, 52): the README's 0.11 cm.
  const Json& p = j["pose"]["position_cm"];
  EXPECT_LT(std::hypot(p[0].get<double>() + 0.5, p[1].get<double>() - 44.0, p[2].get<double>() - 52.0), 0.11) << p;
  // The file it wrote puts the objects of the frame it was fitted to within
  // 0.01 cm of their places (training data) ...
  auto worst_against_truth = [&](const std::string& frame, const std::string& truth) {
    const Json d = Json::parse(Mearm("detect " + frame + " --json --calibration " + dir + "/camera.yaml --truth " + truth).out);
    EXPECT_EQ(d["truth"]["matched"], 12) << frame;
    EXPECT_EQ(d["truth"]["extra"], 0) << frame;
    return d["truth"]["worst_error_cm"].get<double>();
  };
  EXPECT_LT(worst_against_truth(dir + "/table.png", kSource + "/scenes/paper12.json"), 0.01);
  // ... and those of frames it never saw within 0.02 cm (held out).
  for (const char* seed : {"1", "2", "3"}) {
    const std::string frame = dir + "/random" + seed + ".png", truth = dir + "/random" + seed + ".json";
    ASSERT_EQ(Mearm(std::string("render --scene random --seed ") + seed + " --out " + frame + " --truth " + truth).exit_code, 0);
    EXPECT_LT(worst_against_truth(frame, truth), 0.02) << "random layout " << seed;
  }
}

// The whole workflow: chessboard views for the intrinsics, then one frame of
// paper12 for the pose, into one file.
TEST(CliCalibrateCamera, ChessboardThenTableGivesTheOverheadCamera) {
  const std::string dir = ::testing::TempDir() + "/calibrate_camera_board";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/boards");
  // The twin's overhead camera: fovy 32.2 deg at 640x480, no distortion.
  const double f = 240.0 / std::tan(32.2 / 2 * 3.14159265358979323846 / 180);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << f, 0, 319.5, 0, f, 239.5, 0, 0, 1);
  const cv::Mat no_distortion = cv::Mat::zeros(1, 5, CV_64F);
  int i = 0;
  for (const auto& [r, t] : ChessboardPoses()) {
    cv::imwrite(dir + "/boards/view" + std::to_string(i++) + ".png", ChessboardView(K, no_distortion, r, t));
  }
  ASSERT_EQ(Mearm("render --scene paper12 --out " + dir + "/table.png").exit_code, 0);
  const CommandResult r = Mearm("calibrate-camera --chessboard " + dir + "/boards --corners 9x6 --square-cm 2.5 --camera " +
                                dir + "/table.png --json --out " + dir + "/camera.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["intrinsics"]["views_used"], 8);
  EXPECT_NEAR(j["intrinsics"]["fx_px"].get<double>(), f, 0.01 * f);
  EXPECT_NEAR(j["intrinsics"]["cx_px"].get<double>(), 319.5, 10.0);  // the least determined by 8 views; the pose absorbs it
  EXPECT_EQ(j["pose"]["matched"], 12);
  EXPECT_LT(j["pose"]["max_table_error_cm"].get<double>(), 0.1);
  EXPECT_NEAR(j["pose"]["position_cm"][0].get<double>(), -0.5, 0.3);
  EXPECT_NEAR(j["pose"]["position_cm"][1].get<double>(), 44.0, 0.3);
  EXPECT_NEAR(j["pose"]["position_cm"][2].get<double>(), 52.0, 0.6);  // depth trades against focal length
}

TEST(CliCalibrateCamera, BadInputIsNamed) {
  ExpectOneLineError(Mearm("calibrate-camera --out " + Tmp("x.yaml")), 2, "give --chessboard DIR");
  ExpectOneLineError(Mearm("calibrate-camera --chessboard " + ::testing::TempDir() + " --corners 9by6 --out " + Tmp("x.yaml")), 2, "--corners '9by6'");
  const std::string dir = ::testing::TempDir() + "/calibrate_camera_bad";
  std::filesystem::create_directories(dir);
  ASSERT_EQ(Mearm("render --scene paper12 --out " + dir + "/table.png").exit_code, 0);
  std::ofstream(dir + "/elsewhere.json") << R"({"objects": [{"color": "red", "x_cm": 30, "y_cm": 20},
    {"color": "green", "x_cm": 32, "y_cm": 22}, {"color": "blue", "x_cm": 34, "y_cm": 20}, {"color": "red", "x_cm": 30, "y_cm": 25}]})";
  // Outside the camera's view: refused before the camera opens, as every command refuses it.
  ExpectOneLineError(Mearm("calibrate-camera --camera " + dir + "/table.png --layout " + dir + "/elsewhere.json --out " +
                           dir + "/x.yaml"),
                     2, "objects[0] (obj00_red) at (30.00, 20.00) cm: not wholly inside the camera's 640x480 view");
  // Allowed, the fit finds none of them.
  ExpectOneLineError(Mearm("calibrate-camera --camera " + dir + "/table.png --layout " + dir + "/elsewhere.json --out " +
                           dir + "/x.yaml --allow-unsortable"),
                     2, "0 of 4 known objects matched");
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.yaml"));
}

}  // namespace
}  // namespace mearm::testing::cli_test
