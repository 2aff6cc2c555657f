// `mearm sort`: one closed-loop sorting trial on any backend — the options
// become a trial::TrialConfig, the trial library runs it, this prints.
#include <fcntl.h>
#include <signal.h>

#include <cmath>
#include <cstdio>
#include <string_view>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "app/cli_common.h"
#include "app/progress.h"
#include "io/output_dir.h"
#include "trial/event_stream.h"
#include "trial/outputs.h"
#include "trial/run_trial.h"
#include "trial/video.h"

namespace mearm::app {

namespace {

struct SortArgs {
  trial::TrialConfig trial;
  std::string trial_file;
  std::string backend = "sim";
  std::string out = "sort_out";
  std::string video;
  std::string video_camera = "perspective";
  double video_fps = 10.0;
  bool json = false;
  bool no_sleep = false;
  bool allow_unsortable = false;
  bool force = false;
  int events_fd = -1, commands_fd = -1;  ///< a front end's pipes (trial/event_stream.h)
  bool start_paused = false;
  double pace = 0.0;
};

// The trial: --trial FILE's, then every option given on the command line.
trial::TrialConfig ResolveConfig(const GlobalOptions& global, const SortArgs& a, const CLI::App& cmd) {
  trial::TrialConfig c = a.trial_file.empty() ? trial::TrialConfig{} : trial::LoadTrialConfig(a.trial_file);
  auto given = [&](const char* option) { return cmd.count(option) > 0; };
#define MEARM_TAKE(option, field) \
  if (given(option)) c.field = a.trial.field
  MEARM_TAKE("--scene", scene);
  MEARM_TAKE("--layout", layout);
  MEARM_TAKE("--seed", seed);
  MEARM_TAKE("--area", area);
  MEARM_TAKE("--per-color", per_color);
  MEARM_TAKE("--servos", servo_file);
  MEARM_TAKE("--servo-profile", servo_profile);
  MEARM_TAKE("--errors", errors);
  MEARM_TAKE("--errors-file", errors_file);
  MEARM_TAKE("--arm-seed", arm_seed);
  MEARM_TAKE("--profile", detection);
  MEARM_TAKE("--calibration", calibration);
  MEARM_TAKE("--camera-mount", camera_mount);
  MEARM_TAKE("--firmware", firmware);
  MEARM_TAKE("--servo-calibration", servo_calibration);
  MEARM_TAKE("--port", port);
  MEARM_TAKE("--camera", camera);
  MEARM_TAKE("--record-frames", record_frames);
#undef MEARM_TAKE
  if (given("--backend")) {
    bool known = false;
    for (const auto& [b, name] : trial::EnumNames(trial::Backend{})) {
      if (a.backend == name) c.backend = b, known = true;
    }
    if (!known) throw UsageError("sort: --backend '" + a.backend + "': sim, hil or serial");
  }
  if (given("--no-sleep")) c.sleep = false;
  if (given("--allow-unsortable")) c.allow_unsortable = true;
  if (!global.config_path.empty()) c.arm_config = global.config_path;
  return c;
}

// Every output path checked before the trial writes anything: --out holds
// nothing but an earlier trial's results (unless --force), --video and
// --record-frames can be written.
void CheckOutputs(const SortArgs& a, const trial::TrialConfig& c, const CLI::App& cmd) {
  std::vector<std::string> own = trial::TrialOutputNames();
  const std::filesystem::path video(a.video);
  if (!a.video.empty() && std::filesystem::path(a.out) == video.parent_path()) own.push_back(video.filename().string());
  io::CheckOutputDir(a.out, {.option = "sort: --out", .own_names = own, .force = a.force});
  if (!a.video.empty()) io::CheckWritableFile(a.video, "sort: --video", /*folder_made_when_written=*/true);
  if (!c.record_frames.empty()) {
    const bool from_file = !a.trial_file.empty() && cmd.count("--record-frames") == 0;
    io::CheckOutputDir(c.record_frames, {.option = from_file ? "sort: " + a.trial_file + ": record_frames" : "sort: --record-frames",
                                         .own_names = {"frame_*.png", "calibration.yaml"}, .force = a.force});
  }
}

class StartLine : public trial::TrialObserver {
 public:
  StartLine(std::ostream& log, const trial::TrialConfig& c) : log_(log), c_(c) {}
  void OnStart(const std::string& scene, sim::Twin&) override {
    if (c_.backend == trial::Backend::kSerial) {
      log_ << "mearm sort: backend serial on " << c_.port << ", camera " << c_.camera << "\n";
    } else {
      log_ << "mearm sort: " << scene << ", backend " << trial::ToString(c_.backend) << ", seed " << c_.seed << "\n";
    }
  }

 private:
  std::ostream& log_;
  const trial::TrialConfig& c_;
};

ExitCode ReportTwin(std::ostream& log, const trial::TrialResult& r, const SortArgs& a, const trial::VideoObserver* video) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "picked %d, placed %d of %d objects (%zu skipped) in %.1f s simulated, %.1f s wall\n",
                r.twin.picked, r.twin.placed, r.twin.objects, r.sorting.skipped.size(), r.sim_s, r.wall_s);
  for (const std::string& lost : r.expected_lost) log << "expected to lose (outside the admitted area): " << lost << "\n";
  log << buf << "results: " << a.out << "/routes.csv, " << a.out << "/trial.json";
  if (video) log << ", " << a.video << " (" << video->frames() << " frames)";
  log << "\n";
  return r.Sorted() ? ExitCode::kOk : ExitCode::kFailed;
}

ExitCode ReportArm(std::ostream& log, const trial::TrialResult& r, const SortArgs& a, const trial::VideoObserver* video) {
  if (r.end == trial::TrialEnd::kEmergencyStop) log << "interrupted: ESTOP sent, the servos are off until the board is reset\n";
  if (r.end == trial::TrialEnd::kFailed) {
    std::cerr << "mearm: error: " << r.error << " (the trial so far: " << a.out << "/routes.csv, trial.json)\n";
    return ExitCode::kFailed;
  }
  if (r.replayed && r.replay_repeats > 0) {
    log << "camera: all " << *r.replayed << " recorded frames used; the last one was shown " << r.replay_repeats
        << " more times\n";
  }
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%d objects seen, %d picks, %d cleared from the table by the camera's account, %d left, %zu skipped, "
                "%.1f s\n",
                r.seen_first, r.Picks(), r.Cleared(), r.left_on_table, r.sorting.skipped.size(), r.wall_s);
  log << buf << "results: " << a.out << "/routes.csv, " << a.out << "/mirror.csv, " << a.out << "/trial.json";
  if (video && video->frames()) log << ", " << a.video << " (the twin mirroring the arm, " << video->frames() << " frames)";
  log << "\n";
  return r.Sorted() ? ExitCode::kOk : ExitCode::kFailed;
}

// The trial's field a message begins with, as the option that set it; a
// field the --trial file set is named as the file's field.
std::string AsOptions(const std::string& what, const SortArgs& a, const CLI::App& cmd) {
  static const std::pair<std::string, std::string> kFields[] = {
      {"scene and layout:", "--scene and --layout:"}, {"port:", "--port:"}, {"camera:", "--camera:"},
      {"errors:", "--errors:"}, {"arm_seed:", "--arm-seed:"}, {"firmware:", "--firmware:"}, {"servos:", "--servos and --servo-profile:"},
      {"sleep:", "--no-sleep:"}, {"camera_mount", "--camera-mount"}, {"servo_calibration:", "--servo-calibration:"}, {"record_frames ", "--record-frames "},
      {"video fps", "--video-fps"}};
  for (const auto& [field, option] : kFields) {
    if (what.rfind(field, 0) != 0) continue;
    const std::string first_option = option.substr(0, option.find_first_of(" :"));
    const bool from_file = !a.trial_file.empty() && cmd.count(first_option) == 0 && first_option != "--video-fps";
    if (from_file) return a.trial_file + ": " + what;
    std::string in_options = option + what.substr(field.size());
    constexpr std::string_view kFileFlag = "or allow_unsortable";  // sim::NotAdmitted's, from the trial
    const std::size_t flag = in_options.rfind(kFileFlag);
    if (flag != std::string::npos) in_options.replace(flag, kFileFlag.size(), "or --allow-unsortable");
    return in_options;
  }
  return what;
}

trial::TrialInputs LoadInputs(const trial::TrialConfig& config, const SortArgs& a, const CLI::App& cmd) {
  try {
    return trial::LoadTrialInputs(config);
  } catch (const trial::TrialError& e) {
    throw UsageError("sort: " + AsOptions(e.what(), a, cmd));
  }
}

// --events-fd, --commands-fd, --start-paused and --pace: checked before anything runs.
void CheckServing(const SortArgs& a, const CLI::App& cmd) {
  auto open_fd = [](int fd) { return fd >= 0 && ::fcntl(fd, F_GETFD) != -1; };
  if (cmd.count("--events-fd") && (a.events_fd < 3 || !open_fd(a.events_fd))) {
    throw UsageError("sort: --events-fd " + std::to_string(a.events_fd) +
                     ": not an open descriptor above 2 (stdout carries the log): e.g. --events-fd 3 3>events.bin");
  }
  if (cmd.count("--commands-fd") && !open_fd(a.commands_fd)) {
    throw UsageError("sort: --commands-fd " + std::to_string(a.commands_fd) + ": not an open descriptor (0 reads stdin)");
  }
  if (cmd.count("--commands-fd") && !cmd.count("--events-fd")) {
    throw UsageError("sort: --commands-fd needs --events-fd (commands are answered on the event stream)");
  }
  if (a.start_paused && !cmd.count("--commands-fd")) {
    throw UsageError("sort: --start-paused needs --commands-fd (nothing could resume it)");
  }
  if (!std::isfinite(a.pace) || a.pace < 0.0) {
    throw UsageError("sort: --pace " + std::to_string(a.pace) + ": simulated seconds per wall second, 0 (as fast as "
                     "possible) or more");
  }
}

ExitCode RunSort(const GlobalOptions& global, const SortArgs& a, const CLI::App& cmd) {
  CheckServing(a, cmd);
  const trial::TrialConfig config = ResolveConfig(global, a, cmd);
  const trial::TrialInputs inputs = LoadInputs(config, a, cmd);
  CheckOutputs(a, config, cmd);
  std::unique_ptr<trial::VideoObserver> video;
  try {  // the observer checks its fps whether or not --video is given
    video = std::make_unique<trial::VideoObserver>(a.video, a.video_camera, a.video_fps);
  } catch (const trial::TrialError& e) {
    throw UsageError("sort: " + AsOptions(e.what(), a, cmd));
  }
  if (a.video.empty()) video.reset();
  std::ostream& log = a.json ? std::cerr : std::cout;
  StartLine start(log, config);
  TrialProgress progress(log, config.backend);
  trial::RoutesJournal journal(a.out, config.backend);
  trial::ObserverList observers;
  observers.Add(video.get());  // first: a scene without its camera is refused before anything is written
  observers.Add(&journal);
  observers.Add(&start);
  observers.Add(&progress);
  trial::TrialControls controls;
  controls.pace = a.pace;
  if (a.start_paused) controls.supervisor.Pause();
  std::unique_ptr<trial::EventStream> events;
  if (a.events_fd >= 0) {
    ::signal(SIGPIPE, SIG_IGN);  // a front end gone is an EPIPE the stream answers with an emergency stop
    events = std::make_unique<trial::EventStream>(a.events_fd, a.commands_fd, &controls, config.backend);
    observers.Add(events.get());
  }
  const trial::TrialResult r = [&] {
    try {
      return trial::RunTrial(inputs, &observers, &controls);
    } catch (const trial::TrialError& e) {  // bad input found only as the trial starts (the camera's frames, the port)
      throw UsageError("sort: " + AsOptions(e.what(), a, cmd));
    }
  }();
  const std::optional<trial::VideoInfo> info =
      video ? std::optional(trial::VideoInfo{a.video, video->frames()}) : std::nullopt;
  trial::WriteTrialOutputs(a.out, r, info);
  if (a.json) std::cout << trial::TrialJson(r, info).dump(2) << "\n";
  return config.backend == trial::Backend::kSerial ? ReportArm(log, r, a, video.get()) : ReportTwin(log, r, a, video.get());
}

}  // namespace

void RegisterSortCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<SortArgs>();
  trial::TrialConfig& t = a->trial;
  CLI::App* sort = app.add_subcommand("sort", "Run one closed-loop colour-sorting trial (camera -> detection -> PD-PIJ -> servos). "
                                              "Exit 1 when an object is left unsorted.");
  sort->add_option("--trial", a->trial_file, "A trial file (YAML, the keys of trial.yaml); options given here override it");
  sort->add_option("--scene", t.scene, "paper12 (default), random (from --seed), or an MJCF file");
  sort->add_option("--layout", t.layout, "A layout JSON instead of a scene");
  sort->add_option("--area", t.area,
                   "--scene random draws from: admitted (default, the whole admitted area) or paper (the old box)");
  sort->add_option("--per-color", t.per_color, "--scene random: objects of each colour (default 4: the paper's 12; 1..30)");
  sort->add_option("--backend", a->backend,
                   "sim (default): the servo model drives the twin; hil: the firmware ELF in simavr over a pty drives it; "
                   "serial: the Uno on --port, the table seen by --camera");
  sort->add_option("--port", t.port, "--backend serial: the board's port (/dev/ttyACM0, or a `mearm board` pty)");
  sort->add_option("--camera", t.camera,
                   "--backend serial: a V4L2 camera (0, /dev/video2), a video, an image, or a folder of recorded frames");
  sort->add_option("--record-frames", t.record_frames,
                   "Save every frame the controller sees there (frame_NNNN.png + calibration.yaml: what --camera replays)");
  sort->add_option("--servo-calibration", t.servo_calibration,
                   "--backend hil|serial: degrees <-> pulse per joint (default models/mearm/servo_calibration.yaml)");
  sort->add_option("--firmware", t.firmware, "--backend hil: the firmware ELF (default: the build's firmware/mearm_fw.elf)");
  sort->add_option("--profile", t.detection, "Detection profile: default, paper, or a YAML file");
  sort->add_option("--servos", t.servo_file, "Servo model file (default models/mearm/servos.yaml; not --backend serial)");
  sort->add_option("--servo-profile", t.servo_profile,
                   "Profile in the servo file: nominal, arduino or paper (default: the error profile's)");
  sort->add_option("--errors", t.errors, "Error-model profile: nominal (default, no errors), paper or sourced");
  sort->add_option("--errors-file", t.errors_file, "Error-model file (default models/mearm/errors.yaml)");
  sort->add_option("--arm-seed", t.arm_seed,
                   "Run on the arm drawn around the profile's from this seed (a montecarlo --arms campaign's arms.csv "
                   "seed: replays its trial with --scene random --seed <trial seed>); 0 (default): the profile's arm");
  sort->add_option("--seed", t.seed, "Seed of the trial's random processes (recorded; picks the random layout)");
  sort->add_option("--out", a->out, "Folder for routes.csv and trial.json (default sort_out)");
  sort->add_option("--calibration", t.calibration,
                   "Camera calibration YAML for the projection (default: the scene's overhead camera)");
  sort->add_option("--camera-mount", t.camera_mount,
                   "Hang the twin's overhead camera as this YAML says (position_cm, fovy_deg, yaw/tilt/roll_deg)");
  sort->add_option("--video", a->video,
                   "Also record the trial as an H.264 MP4 (rendered offscreen; --backend serial: the twin mirroring the arm)");
  sort->add_option("--video-camera", a->video_camera, "Scene camera for --video (default perspective)");
  sort->add_option("--video-fps", a->video_fps, "Frames per simulated second for --video, in (0, 100] (default 10)");
  sort->add_flag("--allow-unsortable", a->allow_unsortable,
                 "Run a layout with objects outside the admitted area (a test of a failure): it names the objects it "
                 "expects to lose");
  sort->add_flag("--no-sleep", a->no_sleep,
                 "Keep every object in the contact solver all the time (slower; resting objects sleep by default)");
  sort->add_flag("--force", a->force,
                 "Write into --out (and --record-frames) even when it holds files other than an earlier trial's");
  sort->add_option("--pace", a->pace,
                   "Simulated seconds per wall second on the twin: 0 (default) as fast as possible, 1 real time, 10");
  sort->add_option("--events-fd", a->events_fd,
                   "Serve a front end (mearm-panel): the trial's events on this descriptor (README: the event stream)");
  sort->add_option("--commands-fd", a->commands_fd,
                   "With --events-fd: read pause, resume, stop, estop, pick, jog, pace, break from this descriptor "
                   "(0: stdin); its end is an emergency stop");
  sort->add_flag("--start-paused", a->start_paused,
                 "With --commands-fd: connect and arm, then hold before the first frame until `resume`");
  sort->add_flag("--json", a->json, "Print the trial summary as JSON on stdout (progress goes to stderr)");
  sort->callback([a, &global, selected, sort] { *selected = [a, &global, sort] { return RunSort(global, *a, *sort); }; });
}

}  // namespace mearm::app
