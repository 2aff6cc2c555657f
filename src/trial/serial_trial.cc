// A trial on the real arm (or a virtual board): the controller drives the
// Uno over the serial backend and sees the table through a camera; the
// DH table and the next frame judge it; a twin mirrors the arm from STATE.
#include <chrono>
#include <csignal>

#include "capture/frame_sources.h"
#include "config/vision_config.h"
#include "sim/sim_backend.h"
#include "trial/cell.h"
#include "trial/link_events.h"
#include "trial/frame_judge.h"
#include "trial/run_trial.h"
#include "trial/wiring.h"
#include "vision/detector.h"

namespace mearm::trial {

namespace {

control::Supervisor* g_signalled = nullptr;
void OnSignal(int) {
  if (g_signalled) g_signalled->RaiseEmergencyStopFromSignal();
}

// While a trial runs, SIGINT and SIGTERM are an emergency stop; the old
// handlers come back after.
class SignalScope {
 public:
  explicit SignalScope(control::Supervisor* supervisor) {
    g_signalled = supervisor;
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    g_signalled = nullptr;
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

// The camera `config.camera` names, at the calibration's size, recorded when asked.
struct Camera {
  std::unique_ptr<backend::FrameSource> source;
  std::unique_ptr<capture::RecordingSource> recorder;
  backend::FrameSource* frames = nullptr;
  capture::ReplaySource* replay = nullptr;
};

Camera OpenTrialCamera(const TrialInputs& in) {
  Camera c;
  capture::CameraOptions options;
  options.width_px = in.calibration->width_px;
  options.height_px = in.calibration->height_px;
  try {
    c.source = capture::OpenCamera(in.config.camera, options);
  } catch (const capture::CameraError& e) {  // not there, or not the calibration's size: bad input
    throw TrialError(std::string("camera: ") + e.what());
  }
  c.replay = dynamic_cast<capture::ReplaySource*>(c.source.get());
  c.frames = c.source.get();
  if (!in.config.record_frames.empty()) {
    c.recorder = std::make_unique<capture::RecordingSource>(c.source.get(), in.config.record_frames);
    config::SaveCameraCalibration(*in.calibration, in.config.record_frames + "/calibration.yaml");
    c.frames = c.recorder.get();
  }
  return c;
}

// The twin mirroring the arm: an empty cell (the real objects are where the
// camera sees them), unless the config names one.
std::unique_ptr<sim::Twin> MirrorCell(const TrialInputs& in, std::string* name) {
  if (in.config.scene.empty() && in.config.layout.empty()) {
    *name = "empty cell";
    return LoadEmptyCell();
  }
  return LoadCell(in.config, in.arm.model, name);
}


}  // namespace

TrialResult RunSerialTrial(const TrialInputs& in, TrialObserver* observer, TrialControls* controls) {
  const auto wall0 = std::chrono::steady_clock::now();
  TrialResult out;
  out.config = in.config;
  out.calibration_path = in.calibration_path;
  Camera camera = OpenTrialCamera(in);
  out.camera_name = camera.source->name();
  std::unique_ptr<sim::Twin> mirror = MirrorCell(in, &out.scene);
  mirror->SetArmPose(sim::HomePose(in.arm.model));
  CheckPort(in.config.port);
  serial::SerialBackend link(in.config.port, in.servo_calibration);
  link.SetStateHook([&](const mearm_state& state, double t_s) {
    MirrorSample m;
    m.time_s = t_s;
    m.applied_deg = link.AppliedDegrees(state);
    m.flags = state.flags;
    mirror->SetArmPose(sim::PoseFromServoDegrees(m.applied_deg));
    m.s_cm = mirror->SitePositionCm("s");
    out.mirror.push_back(m);
    if (observer) observer->OnLink(ToLinkState(link, state, t_s));
  });
  ControllerWiring wiring(in, in.arm.model, link, *camera.frames, *in.calibration);
  FrameJudge judge(in.arm.model, &link, mirror.get(), wiring.projector(), [observer](const RouteRecord& r, bool judged) {
    if (observer) judged ? observer->OnJudged(r) : observer->OnRoute(r);
  });
  if (observer) observer->OnStart(out.scene, *mirror);
  if (observer) observer->OnController(wiring.View());
  TrialControls own;
  TrialControls* c = controls ? controls : &own;
  {
    SignalScope signals(&c->supervisor);
    try {
      out.sorting = wiring.Run(&judge, observer, nullptr, c);
      out.end = EndOf(out.sorting.end);
    } catch (const backend::BackendError& e) {
      if (judge.records().empty() && out.mirror.empty()) throw;  // nothing began: nothing to keep
      out.end = TrialEnd::kFailed;
      out.error = e.what();
    }
  }
  out.routes = judge.records();
  out.seen_first = judge.seen_first();
  out.left_on_table = judge.left_on_table();
  out.link = link.stats();
  out.hello = link.hello();
  out.last_state = link.last_state();
  out.frames_recorded = camera.recorder ? camera.recorder->saved() : 0;
  if (camera.replay) {
    out.replayed = static_cast<int>(camera.replay->recorded());
    out.replay_repeats = camera.replay->repeats_past_end();
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (observer) observer->OnEnd(out);
  return out;
}

}  // namespace mearm::trial
