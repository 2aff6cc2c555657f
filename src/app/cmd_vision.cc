// `mearm render` and `mearm detect`: the twin's overhead camera and the
// colour detection pipeline from the command line.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "core/json.h"

#include "app/cli_common.h"
#include "core/json_text.h"
#include "io/atomic_file.h"
#include "io/captured_stderr.h"
#include "io/output_dir.h"
#include "media/codecs.h"
#include "config/vision_config.h"
#include "sim/camera.h"
#include "sim/render/offscreen_renderer.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/workspace.h"
#include "trial/cell.h"
#include "vision/detector.h"
#include "vision/truth_match.h"

namespace mearm::app {

namespace {

using Json = nlohmann::ordered_json;

struct RenderArgs {
  std::string scene;
  std::string layout;
  std::string out;
  std::string ids_out;
  std::string truth_out;
  std::string camera = "overhead";
  std::vector<double> pose_deg;
  std::uint64_t seed = 1;
  std::string area = "admitted";
  int per_color = 4;
  bool allow_unsortable = false;
};

struct DetectArgs {
  std::string image;
  std::string profile = "default";
  std::string overlay;
  std::string mapping = "pinhole";
  std::string calibration;
  std::string truth;
  double object_height_cm = 1.0;
  bool json = false;
};

// Cuts a truth comparison's detections off beyond an object's diameter.
constexpr double kTruthGateCm = 2.0;

// Encoded in memory by the path's extension, then written whole (atomically).
void WriteImage(const std::string& path, const cv::Mat& image, const char* what) {
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = media::EncodeImage(std::filesystem::path(path).extension().string(), image, &bytes);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw UsageError(std::string(what) + " " + path + ": cannot encode an image of this kind (use .png)");
  io::WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// "[20, 160]": joint i's limits in degrees.
std::string Limits(const kinematics::ArmModel& m, int i) {
  char text[64];
  std::snprintf(text, sizeof text, "[%g, %g]", RadToDeg(m.joint_limits_rad[i].lo), RadToDeg(m.joint_limits_rad[i].hi));
  return text;
}

ExitCode RunRender(const GlobalOptions& global, const RenderArgs& a) {
  if (a.out.empty()) throw UsageError("render: --out FRAME.png is required");
  const config::ArmConfig cfg = global.LoadConfig();
  std::string scene_name;
  if (!a.scene.empty() && !a.layout.empty()) throw UsageError("render: give --scene or --layout, not both");
  io::CheckWritableFile(a.out, "render: --out");
  if (!a.ids_out.empty()) io::CheckWritableFile(a.ids_out, "render: --ids");
  if (!a.truth_out.empty()) io::CheckWritableFile(a.truth_out, "render: --truth");
  trial::TrialConfig cell;
  cell.scene = a.scene;
  cell.layout = a.layout;
  cell.seed = a.seed;
  if (a.area != "admitted" && a.area != "paper") throw UsageError("render: --area '" + a.area + "' must be admitted or paper");
  cell.area = a.area;
  cell.per_color = a.per_color;
  try {
    cell.Validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("render: ") + e.what());
  }
  std::unique_ptr<sim::Twin> twin = trial::LoadCell(cell, cfg.model, &scene_name);
  const std::vector<sim::LayoutProblem> problems = sim::FindLayoutProblems(*twin, cfg.model, "overhead");
  if (!problems.empty() && !a.allow_unsortable) {
    throw UsageError("render: " + sim::NotAdmitted(problems, (a.layout.empty() ? "--scene " : "--layout ") + scene_name,
                                                   "--allow-unsortable"));
  }
  std::vector<std::string> outside;
  for (const sim::LayoutProblem& p : problems) outside.push_back(p.ToString());
  for (const std::string& o : outside) std::cerr << "mearm render: outside the admitted area: " << o << "\n";
  sim::ArmPose pose = sim::HomePose(cfg.model);
  if (!a.pose_deg.empty()) {
    pose.q_rad = Eigen::Vector3d(DegToRad(a.pose_deg[0]), DegToRad(a.pose_deg[1]), DegToRad(a.pose_deg[2]));
    if (!cfg.model.WithinLimits(pose.q_rad)) {  // the twin's joints stop at the limits: it would show another pose
      throw UsageError("render: --pose " + std::to_string(a.pose_deg[0]) + " " + std::to_string(a.pose_deg[1]) + " " +
                       std::to_string(a.pose_deg[2]) + " deg lies outside joint_limits_deg (theta1 " +
                       Limits(cfg.model, 0) + ", theta2 " + Limits(cfg.model, 1) + ", theta3 " + Limits(cfg.model, 2) +
                       "): give a pose within them");
    }
  }
  twin->SetArmPose(pose);
  const int w = twin->model()->vis.global.offwidth, h = twin->model()->vis.global.offheight;
  if (mj_name2id(twin->model(), mjOBJ_CAMERA, a.camera.c_str()) < 0) {
    throw UsageError("render: --camera '" + a.camera + "': the scene has no such camera (overhead, perspective)");
  }
  sim::OffscreenRenderer renderer(twin->model(), std::min(w, 640), std::min(h, 480));
  WriteImage(a.out, renderer.RenderBgr(twin->model(), twin->data(), a.camera), "--out");
  if (!a.ids_out.empty()) {
    cv::Mat ids = renderer.RenderBodyIds(twin->model(), twin->data(), a.camera), ids16;
    ids.convertTo(ids16, CV_16U, 1.0, 1.0);  // body id + 1, 0 = nothing
    WriteImage(a.ids_out, ids16, "--ids");
  }
  if (!a.truth_out.empty()) {
    const vision::PinholeCamera cam = sim::CameraFromModel(twin->model(), twin->data(), a.camera, renderer.width(), renderer.height());
    Json objects = Json::array();
    for (const sim::ObjectState& o : twin->Objects()) {
      Eigen::Vector2d uv;
      cam.PointToPixel(o.p_B_cm + Eigen::Vector3d(0, 0, 0.5), &uv);
      objects.push_back({{"name", o.name}, {"color", o.color}, {"body_id", o.body_id}, {"x_cm", o.p_B_cm.x()},
                         {"y_cm", o.p_B_cm.y()}, {"z_cm", o.p_B_cm.z()}, {"u_px", uv.x()}, {"v_px", uv.y()}});
    }
    io::WriteFileAtomically(a.truth_out, Json{{"objects", objects}}.dump(2) + "\n");
  }
  std::cout << "rendered " << renderer.width() << "x" << renderer.height() << " (" << sim::OffscreenRenderer::Backend()
            << ") -> " << a.out << "\n";
  return ExitCode::kOk;
}

// The objects of a layout JSON or a `render --truth` file: each one's colour
// and x_cm, y_cm (other keys are ignored).
std::vector<vision::TablePoint> ReadTruth(const std::string& path) {
  std::ifstream in(path);
  if (!in || std::filesystem::is_directory(path)) throw UsageError("detect: --truth " + path + ": cannot read this file");
  std::stringstream text;
  text << in.rdbuf();
  Json j;
  try {
    j = core::ParseJsonText<Json>(text.str(), path);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("detect: --truth ") + e.what());
  }
  if (!j.is_object() || !j.contains("objects") || !j["objects"].is_array()) {
    throw UsageError("detect: --truth " + path + ": expected {\"objects\": [{\"color\", \"x_cm\", \"y_cm\"}]}");
  }
  std::vector<vision::TablePoint> truth;
  for (std::size_t i = 0; i < j["objects"].size(); ++i) {
    const Json& o = j["objects"][i];
    const std::string f = path + ": objects[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("color") || !o["color"].is_string()) throw UsageError("detect: " + f + ".color must be a string");
    for (const char* key : {"x_cm", "y_cm"}) {
      if (!o.contains(key) || !o[key].is_number() || !std::isfinite(o[key].get<double>())) {
        throw UsageError("detect: " + f + "." + key + " must be a finite number (cm)");
      }
    }
    const std::string color = o["color"].get<std::string>();
    const auto& colors = sim::LayoutColors();
    if (std::find(colors.begin(), colors.end(), color) == colors.end()) {
      throw UsageError("detect: " + f + ".color \"" + color + "\" is not one of red, green, blue");
    }
    const Eigen::Vector2d xy(o["x_cm"].get<double>(), o["y_cm"].get<double>());
    if (!sim::OnTable(xy.x(), xy.y())) {
      throw UsageError("detect: " + f + " at (" + std::to_string(xy.x()) + ", " + std::to_string(xy.y()) +
                       ") cm is off the table (" + sim::kTableBounds + ")");
    }
    truth.push_back({color, xy});
  }
  return truth;
}

// The detections' table positions against the truth: "truth" of --json.
Json CompareJson(const Json& objects, const std::vector<vision::TablePoint>& truth, const std::string& path) {
  std::vector<vision::TablePoint> seen;
  for (const Json& o : objects) {
    seen.push_back({o["color"].get<std::string>(), Eigen::Vector2d(o["x_cm"].get<double>(), o["y_cm"].get<double>())});
  }
  const vision::TruthComparison c = vision::CompareWithTruth(seen, truth, kTruthGateCm);
  return {{"file", path},          {"objects", truth.size()},     {"matched", c.matches.size()},
          {"missed", c.missed.size()}, {"extra", c.extra.size()}, {"rms_error_cm", c.rms_error_cm},
          {"worst_error_cm", c.worst_error_cm}};
}

ExitCode RunDetect(const DetectArgs& a) {
  if (!(a.object_height_cm >= 0.0 && a.object_height_cm <= 20.0)) {
    throw UsageError("detect: --object-height-cm " + std::to_string(a.object_height_cm) +
                     " must be in [0, 20] cm (the objects' top face above the table)");
  }
  if (!std::filesystem::exists(a.image)) throw UsageError(a.image + ": no such image file");
  if (!std::filesystem::is_regular_file(a.image)) throw UsageError(a.image + ": not a plain file: give an image file");
  if (!a.overlay.empty()) io::CheckWritableFile(a.overlay, "detect: --overlay");
  cv::Mat frame;
  std::string library_says;
  {
    const io::CapturedStderr library_lines;  // libpng's complaints go into the one line below
    try {
      frame = media::ReadColorImage(a.image);
    } catch (const cv::Exception&) {
    }
    library_says = library_lines.InParentheses();
  }
  if (frame.empty()) {
    throw UsageError(a.image + ": cannot read the image: not a format OpenCV decodes, or corrupt" + library_says);
  }
  const std::optional<std::vector<vision::TablePoint>> truth_points =
      a.truth.empty() ? std::nullopt : std::optional(ReadTruth(a.truth));
  vision::LinearMapping linear;
  vision::PinholeCamera camera = a.calibration.empty() ? ShippedOverheadCamera(frame.cols, frame.rows)
                                                       : config::LoadCameraCalibration(a.calibration);
  if (a.calibration.empty() && (frame.cols != 640 || frame.rows != 480)) {
    throw UsageError("detect: " + a.image + " is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                     ", the twin's camera 640x480: give the camera that took it with --calibration");
  }
  if (frame.cols != camera.width_px || frame.rows != camera.height_px) {
    throw UsageError("detect: " + a.image + " is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                     ", the calibration " + a.calibration + " is for " + std::to_string(camera.width_px) + "x" +
                     std::to_string(camera.height_px) + ": calibrate at this size");
  }
  const vision::DetectionProfile profile = config::ResolveDetectionProfile(a.profile);
  try {
    profile.CheckFitsFrame(frame.cols, frame.rows);
  } catch (const std::invalid_argument& e) {
    throw UsageError("detect: --profile " + a.profile + ": " + e.what());
  }
  const vision::Detector detector(profile);
  const std::vector<vision::Detection> found = detector.Detect(frame);

  if (a.mapping != "pinhole" && a.mapping != "linear") {
    throw UsageError("detect: --mapping '" + a.mapping + "' is not pinhole or linear");
  }
  Json objects = Json::array();
  for (const vision::Detection& d : found) {
    Eigen::Vector2d xy;
    if (a.mapping == "linear") {
      xy = linear.PixelToTable(d.u_px, d.v_px);
    } else {
      if (!vision::CylinderCentreOnTable(camera, d.u_px, d.v_px, a.object_height_cm, &xy)) {
        throw std::runtime_error("detect: the ray through (" + std::to_string(d.u_px) + ", " + std::to_string(d.v_px) +
                                 ") misses the table plane: check the calibration");
      }
    }
    objects.push_back({{"color", d.color}, {"u_px", d.u_px}, {"v_px", d.v_px}, {"area_px", d.area_px},
                       {"x_cm", xy.x()}, {"y_cm", xy.y()}});
  }
  if (!a.overlay.empty()) WriteImage(a.overlay, vision::DrawOverlay(frame, found, profile), "--overlay");
  const Json truth = truth_points ? CompareJson(objects, *truth_points, a.truth) : Json(nullptr);
  if (a.json) {
    Json out = {{"image", a.image}, {"profile", profile.name}, {"mapping", a.mapping}, {"objects", objects}};
    if (!truth.is_null()) out["truth"] = truth;
    std::cout << out.dump(2) << "\n";
  } else {
    std::printf("%zu objects (profile %s, %s mapping)\n", found.size(), profile.name.c_str(), a.mapping.c_str());
    for (const Json& o : objects) {
      std::printf("  %-6s u %7.2f v %7.2f px  area %5d px  ->  x %7.2f y %7.2f cm\n",
                  o["color"].get<std::string>().c_str(), o["u_px"].get<double>(), o["v_px"].get<double>(),
                  o["area_px"].get<int>(), o["x_cm"].get<double>(), o["y_cm"].get<double>());
    }
    if (!truth.is_null()) {
      std::printf("against %s: %d of %d objects matched (%d missed, %d extra), table error rms %.4f cm, worst %.4f cm\n",
                  a.truth.c_str(), truth["matched"].get<int>(), truth["objects"].get<int>(), truth["missed"].get<int>(),
                  truth["extra"].get<int>(), truth["rms_error_cm"].get<double>(), truth["worst_error_cm"].get<double>());
    }
  }
  return ExitCode::kOk;
}

}  // namespace

void RegisterVisionCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto r = std::make_shared<RenderArgs>();
  CLI::App* render = app.add_subcommand("render", "Render the twin's overhead camera offscreen to an image");
  render->add_option("--scene", r->scene, "paper12 (default), random (from --seed), or an MJCF file");
  render->add_option("--seed", r->seed, "Seed of the random layout for --scene random");
  render->add_option("--area", r->area, "--scene random draws from: admitted (default) or paper (the old box)");
  render->add_option("--per-color", r->per_color, "--scene random: objects of each colour (default 4: the paper's 12; 1..30)");
  render->add_option("--layout", r->layout, "A layout JSON {\"objects\": [{\"color\", \"x_cm\", \"y_cm\"}]}");
  render->add_option("--out", r->out, "Output image (PNG)")->required();
  render->add_option("--ids", r->ids_out, "Also write the segmentation: 16-bit PNG of body id + 1");
  render->add_option("--truth", r->truth_out, "Also write the objects' true positions (JSON, cm and px)");
  render->add_option("--camera", r->camera, "Camera name in the scene (default overhead)");
  render->add_flag("--allow-unsortable", r->allow_unsortable,
                   "Render a layout with objects outside the admitted area (each is named on stderr)");
  render->add_option("--pose", r->pose_deg, "Arm pose theta1 theta2 theta3 (deg); default the initial pose")->expected(3);
  render->callback([r, &global, selected] { *selected = [r, &global] { return RunRender(global, *r); }; });

  auto d = std::make_shared<DetectArgs>();
  CLI::App* detect = app.add_subcommand("detect", "Detect coloured objects in an image and project them onto the table");
  detect->add_option("image", d->image, "Input image (PNG, JPEG, ...)")->required();
  detect->add_option("--profile", d->profile, "default, paper, or a profile YAML");
  detect->add_option("--overlay", d->overlay, "Write the frame with the detections drawn");
  detect->add_option("--mapping", d->mapping, "pinhole (default: the camera model, cut at half the objects' height) or linear (the paper's)");
  detect->add_option("--calibration", d->calibration, "Camera calibration YAML (default: the shipped overhead camera)");
  detect->add_option("--object-height-cm", d->object_height_cm, "Height of the objects' top face (default 1)");
  detect->add_option("--truth", d->truth,
                     "Compare with the objects' true places: a layout JSON or a render --truth file (rms and worst error)");
  detect->add_flag("--json", d->json, "Print {\"objects\": [{\"color\", \"u_px\", \"v_px\", \"area_px\", \"x_cm\", \"y_cm\"}]}");
  detect->callback([d, selected] { *selected = [d] { return RunDetect(*d); }; });
}

}  // namespace mearm::app
