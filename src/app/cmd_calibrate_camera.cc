// `mearm calibrate-camera`: the camera calibration file `--calibration`
// reads, for a real overhead camera. Intrinsics and lens distortion from
// chessboard views; the camera's pose from one frame of objects placed at a
// layout's positions (paper12's by default: print it, put the 12 objects on it).
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "core/json.h"

#include "app/cli_common.h"
#include "io/output_dir.h"
#include "capture/frame_sources.h"
#include "config/vision_config.h"
#include "kinematics/arm_model.h"
#include "sim/scene.h"
#include "sim/workspace.h"
#include "vision/camera_calibration.h"
#include "vision/detector.h"

namespace mearm::app {

namespace {

using Json = nlohmann::ordered_json;

struct CameraCalibrationArgs {
  std::string camera;
  std::string layout;
  std::string guess;
  std::string chessboard;
  std::string corners = "9x6";
  double square_cm = 2.5;
  std::string profile = "default";
  double object_height_cm = 1.0;
  std::string out;
  bool json = false;
  bool allow_unsortable = false;
};

cv::Size ParseCorners(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 2 || h < 2 ||
      w > 50 || h > 50) {
    throw UsageError("calibrate-camera: --corners '" + text + "': inner corners as COLUMNSxROWS, each 2..50, e.g. 9x6");
  }
  return {w, h};
}

// --chessboard: intrinsics and distortion from the views; the pose kept.
void FitIntrinsics(const CameraCalibrationArgs& a, cv::Size corners, std::ostream& log, vision::PinholeCamera* camera,
                   Json* report) {
  const std::string option = "calibrate-camera: --chessboard " + a.chessboard;
  std::error_code ec;
  if (!std::filesystem::is_directory(a.chessboard, ec)) {
    throw UsageError(option + ": not a folder: give the folder of chessboard images");
  }
  std::unique_ptr<backend::FrameSource> views = capture::OpenCamera(a.chessboard);
  auto* replay = dynamic_cast<capture::ReplaySource*>(views.get());
  if (!replay) throw UsageError(option + ": a folder of images");
  std::vector<cv::Mat> frames;
  for (std::size_t i = 0; i < replay->recorded(); ++i) frames.push_back(views->Capture());
  vision::IntrinsicsFit fit;
  try {
    fit = vision::CalibrateIntrinsics(frames, corners, a.square_cm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(option + ": " + e.what());
  }
  if (!a.guess.empty() && (fit.camera.width_px != camera->width_px || fit.camera.height_px != camera->height_px)) {
    log << "calibrate-camera: the chessboard views are " << fit.camera.width_px << "x" << fit.camera.height_px
        << ", --guess was for " << camera->width_px << "x" << camera->height_px << ": the views' size is kept\n";
  }
  const Eigen::Isometry3d pose = camera->X_BC;
  *camera = fit.camera;
  camera->X_BC = pose;
  (*report)["intrinsics"] = {{"views", frames.size()},          {"views_used", fit.views_used},
                             {"rms_reprojection_px", fit.rms_reprojection_px},
                             {"fx_px", camera->fx_px},          {"fy_px", camera->fy_px},
                             {"cx_px", camera->cx_px},          {"cy_px", camera->cy_px},
                             {"distortion", camera->distortion}};
  char buf[200];
  std::snprintf(buf, sizeof buf, "intrinsics: %d of %zu views, fx %.1f fy %.1f cx %.1f cy %.1f px, rms %.3f px\n",
                fit.views_used, frames.size(), camera->fx_px, camera->fy_px, camera->cx_px, camera->cy_px,
                fit.rms_reprojection_px);
  log << buf;
}

std::string LayoutPath(const CameraCalibrationArgs& a) {
  return a.layout.empty() ? sim::DataDir() + "/scenes/paper12.json" : a.layout;
}

// The layout the objects stand on obeys the rule every command's does (the
// shipped cell's view and bins): objects that touch, or stand by a bin or
// outside the view, fit a pose badly or not at all. Before any camera opens.
void CheckLayout(const CameraCalibrationArgs& a, const kinematics::ArmModel& arm, std::ostream& log) {
  const std::unique_ptr<sim::Twin> cell = sim::LoadLayoutScene(sim::LoadLayout(LayoutPath(a)), LayoutPath(a));
  const std::vector<sim::LayoutProblem> problems = sim::FindLayoutProblems(*cell, arm, "overhead");
  if (problems.empty()) return;
  if (!a.allow_unsortable) {
    throw UsageError("calibrate-camera: " + sim::NotAdmitted(problems, "--layout " + LayoutPath(a), "--allow-unsortable"));
  }
  for (const sim::LayoutProblem& p : problems) log << "calibrate-camera: outside the admitted area: " << p.ToString() << "\n";
}

// --camera: the pose from one frame of objects standing on a layout's places.
void FitPose(const CameraCalibrationArgs& a, std::ostream& log, vision::PinholeCamera* camera, Json* report) {
  const sim::Layout layout = sim::LoadLayout(LayoutPath(a));
  std::vector<vision::TablePoint> known;
  for (const sim::LayoutObject& o : layout.objects) known.push_back({o.color, {o.x_cm, o.y_cm}});
  std::unique_ptr<backend::FrameSource> source =
      capture::OpenCamera(a.camera, {.width_px = camera->width_px, .height_px = camera->height_px});
  const cv::Mat frame = source->Capture();
  const vision::Detector detector(config::ResolveDetectionProfile(a.profile));
  const std::vector<vision::Detection> found = detector.Detect(frame);
  const vision::PoseFit fit = vision::FitCameraPose(*camera, found, known, a.object_height_cm);
  *camera = fit.camera;
  const Eigen::Vector3d p = camera->X_BC.translation();
  (*report)["pose"] = {{"detections", found.size()},
                       {"known", known.size()},
                       {"matched", fit.matches.size()},
                       {"rms_reprojection_px", fit.rms_reprojection_px},
                       {"rms_table_error_cm", fit.rms_table_error_cm},
                       {"max_table_error_cm", fit.max_table_error_cm},
                       {"position_cm", {p.x(), p.y(), p.z()}}};
  char buf[240];
  std::snprintf(buf, sizeof buf,
                "pose: %zu of %zu objects matched (%zu detected); camera at (%.2f, %.2f, %.2f) cm; "
                "rms %.2f px; on the table rms %.3f cm, worst %.3f cm\n",
                fit.matches.size(), known.size(), found.size(), p.x(), p.y(), p.z(), fit.rms_reprojection_px,
                fit.rms_table_error_cm, fit.max_table_error_cm);
  log << buf;
  if (fit.max_table_error_cm > 0.3) {
    log << "calibrate-camera: an object is " << fit.max_table_error_cm
        << " cm off after the fit: check that every object stands on its place (and the intrinsics)\n";
  }
}

ExitCode RunCalibrateCamera(const GlobalOptions& global, const CameraCalibrationArgs& a) {
  if (a.camera.empty() && a.chessboard.empty()) {
    throw UsageError("calibrate-camera: give --chessboard DIR (intrinsics), --camera SPEC (the pose over the table), or both");
  }
  if (!(a.square_cm > 0 && a.square_cm <= 100)) throw UsageError("calibrate-camera: --square-cm must be in (0, 100] cm");
  if (!(a.object_height_cm >= 0 && a.object_height_cm <= 20)) {
    throw UsageError("calibrate-camera: --object-height-cm must be in [0, 20] cm");
  }
  io::CheckWritableFile(a.out, "calibrate-camera: --out");
  const cv::Size corners = ParseCorners(a.corners);
  // Where the pose starts: the guess file, else the shipped overhead camera.
  vision::PinholeCamera camera = a.guess.empty() ? ShippedOverheadCamera(640, 480) : config::LoadCameraCalibration(a.guess);
  Json report = Json::object();
  std::ostream& log = a.json ? std::cerr : std::cout;
  try {
    if (!a.camera.empty()) CheckLayout(a, global.LoadConfig().model, log);
    if (!a.chessboard.empty()) {
      FitIntrinsics(a, corners, log, &camera, &report);
    } else if (a.guess.empty()) {
      log << "calibrate-camera: no --chessboard: the shipped camera's intrinsics (fovy 32.2 deg) are used\n";
    }
    if (!a.camera.empty()) FitPose(a, log, &camera, &report);
  } catch (const capture::CameraError& e) {  // a camera, folder or image that is not there or not right: bad input
    throw UsageError(std::string("calibrate-camera: ") + e.what());
  } catch (const sim::SimError& e) {  // the layout
    throw UsageError(std::string("calibrate-camera: --layout ") + e.what());
  }
  config::SaveCameraCalibration(camera, a.out);
  report["out"] = a.out;
  if (a.json) std::cout << report.dump(2) << "\n";
  log << "calibration: " << a.out << " (mearm sort --backend serial --calibration " << a.out << ")\n";
  return ExitCode::kOk;
}

}  // namespace

void RegisterCameraCalibrationCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<CameraCalibrationArgs>();
  CLI::App* c = app.add_subcommand(
      "calibrate-camera",
      "Write a camera calibration file: intrinsics from chessboard views, the pose from objects placed on a layout");
  c->add_option("--chessboard", a->chessboard, "A folder of chessboard views (intrinsics and lens distortion)");
  c->add_option("--corners", a->corners, "The chessboard's inner corners, COLUMNSxROWS (default 9x6)");
  c->add_option("--square-cm", a->square_cm, "The chessboard's square size, cm (default 2.5)");
  c->add_option("--camera", a->camera,
                "A frame of the table with objects on the layout's places: a camera (0, /dev/video2), an image or a folder");
  c->add_option("--layout", a->layout, "Where the objects stand (default scenes/paper12.json)");
  c->add_option("--guess", a->guess,
                "A calibration to start from: its intrinsics (unless --chessboard) and a pose within a few cm "
                "(default: 52 cm over (-0.5, 44), looking down)");
  c->add_option("--profile", a->profile, "Detection profile: default, paper, or a YAML file");
  c->add_option("--object-height-cm", a->object_height_cm, "The objects' height (default 1)");
  c->add_option("--out", a->out, "The calibration file to write")->required();
  c->add_flag("--json", a->json, "Print the fit as JSON");
  c->add_flag("--allow-unsortable", a->allow_unsortable,
              "Take a --layout with objects outside the admitted area (README: the workspace), naming them");
  c->callback([a, &global, selected] { *selected = [a, &global] { return RunCalibrateCamera(global, *a); }; });
}

}  // namespace mearm::app
