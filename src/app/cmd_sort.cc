// `mearm sort`: one closed-loop sorting trial on the twin.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/videoio.hpp>

#include "app/cli_common.h"
#include "app/hardware_trial.h"
#include "app/scene_arg.h"
#include "app/trial_runner.h"
#include "capture/frame_sources.h"
#include "config/error_config.h"
#include "config/servo_calibration.h"
#include "config/servo_config.h"
#include "config/vision_config.h"
#include "control/sorting_controller.h"
#include "sim/camera.h"
#include "sim/render/rendered_camera.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/trial_judge.h"
#include "stats/seeding.h"

namespace mearm::app {

namespace {

using Json = nlohmann::ordered_json;

struct SortArgs {
  std::string scene;
  std::string layout;
  std::string backend = "sim";
  std::string profile = "default";
  std::string out = "sort_out";
  std::string servos;
  std::string servo_profile;  // default: the error profile's
  std::string errors = "nominal";
  std::string errors_file;
  std::string calibration;
  std::string firmware;
  std::string servo_calibration;
  std::string port;
  std::string camera;
  std::string record_frames;
  std::string video;
  std::string video_camera = "perspective";
  double video_fps = 10.0;
  std::uint64_t seed = 1;
  bool json = false;
  bool no_sleep = false;
};

// Frames of a scene camera every 1/fps of simulated time, into an MP4.
class VideoRecorder {
 public:
  VideoRecorder(sim::OffscreenRenderer* renderer, const std::string& path, const std::string& camera, double fps)
      : renderer_(renderer), camera_(camera), period_s_(1.0 / fps) {
    writer_.open(path, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                 cv::Size(renderer->width(), renderer->height()));
    if (!writer_.isOpened()) {
      throw UsageError("sort: --video " + path + ": OpenCV cannot write an MP4 there (check the folder and that "
                       "OpenCV has its FFmpeg backend)");
    }
  }
  void OnStep(const sim::Twin& twin) {
    if (twin.time_s() + 1e-9 < next_s_) return;
    next_s_ += period_s_;
    writer_.write(renderer_->RenderBgr(twin.model(), twin.data(), camera_));
    ++frames_;
  }
  int frames() const { return frames_; }

 private:
  sim::OffscreenRenderer* renderer_;
  std::string camera_;
  double period_s_, next_s_ = 0.0;
  cv::VideoWriter writer_;
  int frames_ = 0;
};

std::string SkipLine(const control::Skip& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "  skipped %s at (%.2f, %.2f) cm: ", s.color.c_str(), s.xy_cm.x(), s.xy_cm.y());
  return buf + s.reason + "\n";
}

// Progress lines: on stdout, or on stderr when stdout carries JSON.
class Progress : public TrialObserver {
 public:
  explicit Progress(std::ostream& out) : out_(out) {}
  void OnRoute(const sim::RouteRow& row) override {
    const control::Route& r = row.route;
    char buf[200];
    std::snprintf(buf, sizeof buf, "  object %2d %-5s %-5s -> (%6.2f, %6.2f, %5.2f) cm  %2d it  |e| %.3f cm\n", r.object,
                  r.color.c_str(), std::string(control::ToString(r.step)).c_str(), r.target_cm.x(), r.target_cm.y(), r.target_cm.z(), r.iterations,
                  row.err_cm.norm());
    out_ << buf << std::flush;
  }
  void OnMissedPick(int object) override { out_ << "  object " << object << ": not picked\n"; }
  void OnSkip(const control::Skip& s) override { out_ << SkipLine(s); }

 private:
  std::ostream& out_;
};

// Progress of a trial on the real arm (or a virtual board).
class HardwareProgress : public HardwareObserver {
 public:
  explicit HardwareProgress(std::ostream& out) : out_(out) {}
  void OnRoute(const HardwareRouteRow& row) override {
    const control::Route& r = row.route;
    char buf[220];
    std::snprintf(buf, sizeof buf,
                  "  object %2d %-5s %-5s -> (%6.2f, %6.2f, %5.2f) cm  %2d it  commanded |e| %.3f cm, applied |e| %.3f cm\n",
                  r.object, r.color.c_str(), std::string(control::ToString(r.step)).c_str(), r.target_cm.x(), r.target_cm.y(), r.target_cm.z(),
                  r.iterations, (row.commanded_cm - r.target_cm).norm(), (row.applied_cm - r.target_cm).norm());
    out_ << buf << std::flush;
  }
  void OnCleared(const HardwareRouteRow& row) override {
    if (!row.cleared) out_ << "  object " << row.route.object << ": still on the table in the next frame\n";
  }
  void OnSkip(const control::Skip& s) override { out_ << SkipLine(s); }

 private:
  std::ostream& out_;
};

// `--backend serial`: the Uno over --port, the table through --camera.
int RunSerialSort(const GlobalOptions& global, const SortArgs& a) {
  if (a.port.empty()) throw UsageError("sort: --backend serial needs --port (the Uno's, e.g. /dev/ttyACM0, or a `mearm board` pty)");
  if (a.camera.empty()) {
    throw UsageError("sort: --backend serial needs --camera (a camera index like 0, a video, an image, or a folder of frames)");
  }
  if (!a.video.empty() && !(a.video_fps > 0 && a.video_fps <= 100)) throw UsageError("sort: --video-fps must be in (0, 100]");
  if (a.errors != "nominal" || !a.errors_file.empty()) {
    throw UsageError("sort: --errors draws the twin's errors: the real arm brings its own (not with --backend serial)");
  }
  const config::ArmConfig cfg = global.LoadConfig();
  // The camera's calibration: given, or the one a recorded folder carries.
  std::string calibration_path = a.calibration;
  if (calibration_path.empty() && std::filesystem::is_directory(a.camera) &&
      std::filesystem::exists(a.camera + "/calibration.yaml")) {
    calibration_path = a.camera + "/calibration.yaml";
  }
  if (calibration_path.empty()) {
    throw UsageError("sort: --camera " + a.camera + " needs --calibration FILE (the camera's intrinsics and its pose "
                     "over the table; README: the camera calibration file)");
  }
  HardwareSetup setup;
  setup.arm = &cfg;
  setup.port = a.port;
  setup.calibration = config::LoadCameraCalibration(calibration_path);
  setup.profile = config::ResolveDetectionProfile(a.profile);
  setup.servo_calibration = config::LoadServoCalibration(
      a.servo_calibration.empty() ? config::ShippedServoCalibrationPath() : a.servo_calibration);
  capture::CameraOptions camera_options;
  camera_options.width_px = setup.calibration.width_px;
  camera_options.height_px = setup.calibration.height_px;
  std::unique_ptr<backend::FrameSource> camera = capture::OpenCamera(a.camera, camera_options);
  auto* replay = dynamic_cast<capture::ReplaySource*>(camera.get());
  std::unique_ptr<capture::RecordingSource> recorder;
  setup.camera = camera.get();
  if (!a.record_frames.empty()) {
    std::error_code same_ec;
    if (std::filesystem::equivalent(a.record_frames, a.camera, same_ec)) {
      throw UsageError("sort: --record-frames " + a.record_frames + " is the folder --camera replays: record elsewhere");
    }
    recorder = std::make_unique<capture::RecordingSource>(camera.get(), a.record_frames);
    config::SaveCameraCalibration(setup.calibration, a.record_frames + "/calibration.yaml");
    setup.camera = recorder.get();
  }
  // The twin mirrors the arm: posed from every STATE the firmware sends. Its
  // cell is empty (the real objects are where the camera sees them), unless
  // --scene or --layout gives one.
  std::string scene_name = "empty cell";
  std::unique_ptr<sim::Twin> mirror =
      a.scene.empty() && a.layout.empty() ? sim::LoadLayoutScene(sim::Layout{}, "mirror")
                                          : LoadSceneArg("sort", a.scene, a.layout, a.seed, cfg.model, &scene_name);
  mirror->SetArmPose(sim::HomePose(cfg.model));
  setup.mirror = mirror.get();
  std::unique_ptr<sim::OffscreenRenderer> renderer;
  cv::VideoWriter video;
  if (!a.video.empty()) {  // the mirror's poses, rendered after the trial (the link's timing untouched)
    if (mj_name2id(mirror->model(), mjOBJ_CAMERA, a.video_camera.c_str()) < 0) {
      throw UsageError("sort: --video-camera '" + a.video_camera + "': the scene has no such camera");
    }
    renderer = std::make_unique<sim::OffscreenRenderer>(mirror->model(), 640, 480);
    video.open(a.video, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 10.0, cv::Size(640, 480));
    if (!video.isOpened()) throw UsageError("sort: --video " + a.video + ": OpenCV cannot write an MP4 there");
  }

  // --out checked now, written after the trial: a board that is not there
  // leaves an earlier trial's results as they were.
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  const std::string probe = a.out + "/.mearm_write_check";
  if (!std::ofstream(probe)) throw UsageError("sort: --out " + a.out + ": cannot write there");
  std::filesystem::remove(probe, ec);
  std::ostream& log = a.json ? std::cerr : std::cout;
  log << "mearm sort: backend serial on " << a.port << ", camera " << camera->name() << "\n";
  HardwareProgress progress(log);
  const HardwareOutcome o = RunHardwareTrial(setup, &progress);

  std::ofstream routes(a.out + "/routes.csv");
  routes << HardwareRoutesCsvHeader();
  for (const HardwareRouteRow& row : o.rows) routes << HardwareRoutesCsvLine(row);
  routes.close();
  std::ofstream mirror_csv(a.out + "/mirror.csv");
  mirror_csv << "time_s,theta1_deg,theta2_deg,theta3_deg,pitch_deg,gripper_deg,flags,s_x_cm,s_y_cm,s_z_cm\n";
  for (const MirrorSample& m : o.mirror) {
    char buf[240];
    std::snprintf(buf, sizeof buf, "%.3f,%.2f,%.2f,%.2f,%.2f,%.2f,%u,%.4f,%.4f,%.4f\n", m.time_s, m.applied_deg[0],
                  m.applied_deg[1], m.applied_deg[2], m.applied_deg[3], m.applied_deg[4], m.flags, m.s_cm.x(),
                  m.s_cm.y(), m.s_cm.z());
    mirror_csv << buf;
  }
  mirror_csv.close();
  // One frame per STATE (10 a second): the video runs at the arm's own pace.
  int video_frames = 0;
  for (const MirrorSample& m : o.mirror) {
    if (!renderer) break;
    mirror->SetArmPose(sim::PoseFromServoDegrees(m.applied_deg));
    video.write(renderer->RenderBgr(mirror->model(), mirror->data(), a.video_camera));
    ++video_frames;
  }
  video.release();
  Json skipped = Json::array();
  for (const control::Skip& s : o.result.skipped) {
    skipped.push_back({{"color", s.color}, {"x_cm", s.xy_cm.x()}, {"y_cm", s.xy_cm.y()}, {"reason", s.reason}});
  }
  const serial::LinkStats& s = o.link;
  const Json trial = {
      {"backend", "serial"}, {"port", a.port}, {"camera", camera->name()}, {"calibration", calibration_path},
      {"board", {{"protocol", o.hello.protocol_version}, {"firmware", o.hello.firmware_version},
                 {"reset_cause", o.hello.reset_cause}}},
      {"link", {{"round_trips", s.round_trips}, {"retries", s.retries}, {"timeouts", s.timeouts}, {"nacks", s.nacks},
                {"bad_frames", s.bad_frames}, {"states", s.states},
                {"mean_round_trip_ms", 1e3 * s.MeanRoundTripS()}, {"max_round_trip_ms", 1e3 * s.max_round_trip_s},
                {"board_crc_errors", o.last_state.crc_errors}, {"board_overruns", o.last_state.overrun_errors},
                {"board_framing_errors", o.last_state.framing_errors}}},
      {"seen_first", o.seen_first}, {"picks", o.Picks()}, {"cleared", o.Cleared()}, {"left_on_table", o.left_on_table},
      {"skipped", skipped}, {"routes", o.rows.size()}, {"frames", o.result.frames},
      {"frames_recorded", recorder ? recorder->saved() : 0},
      {"replayed", replay ? Json(replay->recorded()) : Json(nullptr)},
      {"replay_repeats", replay ? replay->repeats_past_end() : 0},
      {"mirror_states", o.mirror.size()}, {"mirror_scene", scene_name},
      {"video", a.video.empty() ? Json(nullptr) : Json(a.video)}, {"video_frames", video_frames},
      {"interrupted", o.interrupted},
      {"error", o.error.empty() ? Json(nullptr) : Json(o.error)}, {"wall_s", o.wall_s}};
  std::ofstream(a.out + "/trial.json") << trial.dump(2) << "\n";
  if (a.json) std::cout << trial.dump(2) << "\n";
  if (o.interrupted) log << "interrupted: ESTOP sent, the servos are off until the board is reset\n";
  if (!o.error.empty()) {
    std::cerr << "mearm: error: " << o.error << " (the trial so far: " << a.out << "/routes.csv, trial.json)\n";
    return kExitFailed;
  }
  if (replay && replay->repeats_past_end() > 0) {
    log << "camera: all " << replay->recorded() << " recorded frames used; the last one was shown "
        << replay->repeats_past_end() << " more times\n";
  }
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%d objects seen, %d picks, %d cleared from the table by the camera's account, %d left, %zu skipped, "
                "%.1f s\n",
                o.seen_first, o.Picks(), o.Cleared(), o.left_on_table, o.result.skipped.size(), o.wall_s);
  log << buf << "results: " << a.out << "/routes.csv, " << a.out << "/mirror.csv, " << a.out << "/trial.json";
  if (video_frames) log << ", " << a.video << " (the twin mirroring the arm, " << video_frames << " frames)";
  log << "\n";
  return !o.interrupted && o.left_on_table == 0 && o.result.skipped.empty() ? kExitOk : kExitFailed;
}

int RunSort(const GlobalOptions& global, const SortArgs& a) {
  if (a.backend == "hil" && !HaveHilBackend()) {
    throw UsageError("sort: --backend hil is not in this build: install gcc-avr, avr-libc and libsimavr-dev, then rebuild");
  }
  if (a.backend == "serial") return RunSerialSort(global, a);
  if (a.backend != "sim" && a.backend != "hil") {
    throw UsageError("sort: --backend '" + a.backend + "': sim, hil or serial");
  }
  if (!a.camera.empty() || !a.port.empty()) {
    throw UsageError("sort: --camera and --port are for --backend serial (the twin renders its own camera)");
  }
  const config::ArmConfig cfg = global.LoadConfig();
  std::string scene_name;
  std::unique_ptr<sim::Twin> twin = LoadSceneArg("sort", a.scene, a.layout, a.seed, cfg.model, &scene_name);
  TrialSetup setup;
  setup.arm = &cfg;
  setup.errors = config::LoadErrorProfile(a.errors_file.empty() ? config::ShippedErrorConfigPath() : a.errors_file,
                                          a.errors);
  // The seed's stream 1, as trial i of `mearm montecarlo` (whose trials.csv
  // lists each trial's seed): `--scene random --seed <it>` replays that trial.
  setup.error_seed = stats::DeriveSeed(a.seed, 1);
  const std::string servo_profile = a.servo_profile.empty() ? setup.errors.servo_profile : a.servo_profile;
  setup.servos = config::LoadServoProfile(a.servos.empty() ? config::ShippedServoConfigPath() : a.servos, servo_profile);
  setup.profile = config::ResolveDetectionProfile(a.profile);
  if (!a.calibration.empty()) setup.calibration = config::LoadCameraCalibration(a.calibration);
  setup.sleep = !a.no_sleep;
  setup.backend = a.backend;
  setup.firmware_elf = a.firmware;
  setup.servo_calibration = config::LoadServoCalibration(
      a.servo_calibration.empty() ? config::ShippedServoCalibrationPath() : a.servo_calibration);
  setup.record_frames_dir = a.record_frames;
  if (!a.video.empty()) {
    if (mj_name2id(twin->model(), mjOBJ_CAMERA, a.video_camera.c_str()) < 0) {
      throw UsageError("sort: --video-camera '" + a.video_camera + "': the scene has no such camera");
    }
    if (!(a.video_fps > 0 && a.video_fps <= 100)) throw UsageError("sort: --video-fps must be in (0, 100]");
  }
  // Every input checked before an earlier trial's results are overwritten.
  std::error_code ec;
  std::filesystem::create_directories(a.out, ec);
  std::ofstream routes(a.out + "/routes.csv");
  if (!routes) throw UsageError("sort: --out " + a.out + ": cannot write routes.csv there");

  std::unique_ptr<VideoRecorder> video;
  std::ostream& log = a.json ? std::cerr : std::cout;
  log << "mearm sort: " << scene_name << ", backend " << a.backend << ", seed " << a.seed << "\n";
  Progress progress(log);
  const TrialOutcome outcome = RunTrial(*twin, setup, &progress, [&](sim::SimBackend& backend, sim::RenderedCamera& camera) {
    if (a.video.empty()) return;
    video = std::make_unique<VideoRecorder>(&camera.renderer(), a.video, a.video_camera, a.video_fps);
    backend.SetStepHook([&](const sim::Twin& t) { video->OnStep(t); });
  });
  const sim::TrialSummary& summary = outcome.summary;
  const control::SortingResult& result = outcome.result;
  const double wall_s = outcome.wall_s;

  routes << sim::RoutesCsvHeader();
  for (const sim::RouteRow& row : outcome.rows) routes << sim::RoutesCsvLine(row);
  routes.close();
  Json per_color = Json::object();
  for (const auto& [color, counts] : summary.per_color) per_color[color] = {{"picked", counts[0]}, {"placed", counts[1]}};
  Json skipped = Json::array();
  for (const control::Skip& s : result.skipped) {
    skipped.push_back({{"color", s.color}, {"x_cm", s.xy_cm.x()}, {"y_cm", s.xy_cm.y()}, {"reason", s.reason}});
  }
  Json outcomes = Json::array();
  for (const sim::ObjectOutcome& o : summary.outcomes) {
    outcomes.push_back({{"name", o.name}, {"color", o.color}, {"x_cm", o.p_B_cm.x()}, {"y_cm", o.p_B_cm.y()},
                        {"z_cm", o.p_B_cm.z()}, {"in_bin", o.in_bin}});
  }
  Json link = nullptr;
  if (outcome.link) {
    const serial::LinkStats& s = *outcome.link;
    link = {{"round_trips", s.round_trips},
            {"retries", s.retries},
            {"nacks", s.nacks},
            {"mean_round_trip_ms", 1e3 * s.MeanRoundTripS()},
            {"max_round_trip_ms", 1e3 * s.max_round_trip_s}};
  }
  const Json trial = {{"scene", scene_name},  {"backend", a.backend}, {"link", link},           {"seed", a.seed},
                      {"servo_profile", servo_profile}, {"errors", a.errors},
                      {"objects", summary.objects}, {"picked", summary.picked}, {"placed", summary.placed},
                      {"routes", outcome.rows.size()}, {"frames", result.frames}, {"per_color", per_color},
                      {"skipped", skipped}, {"sim_s", outcome.sim_s},     {"wall_s", wall_s},
                      {"warnings", outcome.warnings}, {"sleep", !a.no_sleep},
                      {"video", a.video.empty() ? Json(nullptr) : Json(a.video)},
                      {"video_frames", video ? video->frames() : 0}, {"final_objects", outcomes}};
  std::ofstream(a.out + "/trial.json") << trial.dump(2) << "\n";
  if (a.json) std::cout << trial.dump(2) << "\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "picked %d, placed %d of %d objects (%zu skipped) in %.1f s simulated, %.1f s wall\n",
                summary.picked, summary.placed, summary.objects, result.skipped.size(), outcome.sim_s, wall_s);
  log << buf << "results: " << a.out << "/routes.csv, " << a.out << "/trial.json";
  if (video) log << ", " << a.video << " (" << video->frames() << " frames)";
  log << "\n";
  return summary.placed == summary.objects ? kExitOk : kExitFailed;
}

}  // namespace

void RegisterSortCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<SortArgs>();
  CLI::App* sort = app.add_subcommand("sort", "Run one closed-loop colour-sorting trial (camera -> detection -> PD-PIJ -> servos). "
                                              "Exit 1 when an object is left unsorted.");
  sort->add_option("--scene", a->scene, "paper12 (default), random (from --seed), or an MJCF file");
  sort->add_option("--layout", a->layout, "A layout JSON instead of a scene");
  sort->add_option("--backend", a->backend,
                   "sim (default): the servo model drives the twin; hil: the firmware ELF in simavr over a pty drives it; "
                   "serial: the Uno on --port, the table seen by --camera");
  sort->add_option("--port", a->port, "--backend serial: the board's port (/dev/ttyACM0, or a `mearm board` pty)");
  sort->add_option("--camera", a->camera,
                   "--backend serial: a V4L2 camera (0, /dev/video2), a video, an image, or a folder of recorded frames");
  sort->add_option("--record-frames", a->record_frames,
                   "Save every frame the controller sees there (frame_NNNN.png + calibration.yaml: what --camera replays)");
  sort->add_option("--servo-calibration", a->servo_calibration,
                   "--backend hil|serial: degrees <-> pulse per joint (default models/mearm/servo_calibration.yaml)");
  sort->add_option("--firmware", a->firmware, "--backend hil: the firmware ELF (default: the build's firmware/mearm_fw.elf)");
  sort->add_option("--profile", a->profile, "Detection profile: default, paper, or a YAML file");
  sort->add_option("--servos", a->servos, "Servo model file (default models/mearm/servos.yaml)");
  sort->add_option("--servo-profile", a->servo_profile,
                   "Profile in the servo file: nominal or arduino (default: the error profile's)");
  sort->add_option("--errors", a->errors, "Error-model profile: nominal (default, no errors) or paper");
  sort->add_option("--errors-file", a->errors_file, "Error-model file (default models/mearm/errors.yaml)");
  sort->add_option("--seed", a->seed, "Seed of the trial's random processes (recorded; picks the random layout)");
  sort->add_option("--out", a->out, "Folder for routes.csv and trial.json (default sort_out)");
  sort->add_option("--calibration", a->calibration,
                   "Camera calibration YAML for the projection (default: the scene's overhead camera)");
  sort->add_option("--video", a->video,
                   "Also record the trial as an MP4 (rendered offscreen; --backend serial: the twin mirroring the arm)");
  sort->add_option("--video-camera", a->video_camera, "Scene camera for --video (default perspective)");
  sort->add_option("--video-fps", a->video_fps, "Frames per simulated second for --video (default 10)");
  sort->add_flag("--no-sleep", a->no_sleep,
                 "Keep every object in the contact solver all the time (slower; resting objects sleep by default)");
  sort->add_flag("--json", a->json, "Print the trial summary as JSON on stdout (progress goes to stderr)");
  sort->callback([a, &global, selected] { *selected = [a, &global] { return RunSort(global, *a); }; });
}

}  // namespace mearm::app
