// A trial on the twin: the servo model (sim) or the firmware in simavr (hil)
// drives it, its rendered camera feeds the controller, its physics judges.
#include <chrono>

#include "capture/frame_sources.h"
#include "config/vision_config.h"
#include "sim/camera.h"
#include "sim/render/rendered_camera.h"
#include "sim/sim_backend.h"
#include "stats/seeding.h"
#include "trial/cell.h"
#include "trial/link_events.h"
#include "trial/pacer.h"
#include "trial/physics_judge.h"
#include "trial/run_trial.h"
#include "trial/wiring.h"
#include "vision/detector.h"
#ifdef MEARM_HAVE_HIL
#include "hil/hil_backend.h"
#endif

namespace mearm::trial {

namespace {

// The arm backend of a twin trial: the servo model, or the firmware in
// simavr over a pty (hil); `twin_servos` are the servos moving the twin.
struct TwinBackend {
  std::unique_ptr<sim::SimBackend> sim;
#ifdef MEARM_HAVE_HIL
  std::unique_ptr<hil::HilBackend> hil;
#endif
  backend::ArmBackend* arm = nullptr;
  sim::SimBackend* twin_servos = nullptr;
  serial::SerialBackend* link = nullptr;  ///< hil: the serial link to the firmware
};

TwinBackend MakeBackend(const TrialInputs& in, sim::Twin* twin) {
  TwinBackend b;
  b.sim = std::make_unique<sim::SimBackend>(twin, in.servos);
  b.arm = b.twin_servos = b.sim.get();
#ifdef MEARM_HAVE_HIL
  if (in.config.backend == Backend::kHil) {
    const std::string elf = in.config.firmware.empty() ? hil::DefaultFirmwareElf() : in.config.firmware;
    b.hil = std::make_unique<hil::HilBackend>(elf, twin, in.servos, in.servo_calibration);
    b.arm = b.hil.get();
    b.twin_servos = b.hil->rig().twin_backend();
    b.link = &b.hil->link();
  }
#endif
  return b;
}


// The overhead camera moved to a mount after admission (which stays the
// scene camera's, as random layouts are drawn): what it no longer sees goes unsorted.
void HangCamera(const sim::CameraMount& mount, const std::string& file, sim::Twin* twin) {
  try {
    sim::SetMount(mount, "overhead", twin);
  } catch (const sim::SimError& e) {
    throw TrialError("camera_mount " + file + ": " + e.what());
  }
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}


// What the controller sees: the rendered camera (pixel noise on), recorded
// when asked, and the calibration it projects with (the errors' belief).
struct TwinCamera {
  explicit TwinCamera(sim::Twin* twin) : rendered(twin) {}
  sim::RenderedCamera rendered;
  std::unique_ptr<capture::RecordingSource> recorder;
  backend::FrameSource* frames = &rendered;
  vision::PinholeCamera pinhole;
};

std::unique_ptr<TwinCamera> MakeCamera(const TrialInputs& in, const sim::ErrorDraw& errors, sim::Twin* twin) {
  auto c = std::make_unique<TwinCamera>(twin);
  c->rendered.SetPixelNoise(errors.pixel_noise_std, errors.pixel_noise_seed);
  c->rendered.SetShake(errors.camera_shake_std_deg, errors.camera_shake_seed);
  c->pinhole = sim::BelievedCamera(
      in.calibration ? *in.calibration : sim::CameraFromModel(twin->model(), twin->data(), "overhead", 640, 480), errors);
  if (!in.config.record_frames.empty()) {
    c->recorder = std::make_unique<capture::RecordingSource>(&c->rendered, in.config.record_frames);
    config::SaveCameraCalibration(c->pinhole, in.config.record_frames + "/calibration.yaml");
    c->frames = c->recorder.get();
  }
  return c;
}

// Every observer the backends feed: the pace and the physics steps, the link's STATEs.
void HookObservers(TwinBackend* backend, TrialObserver* observer, Pacer* pacer) {
  backend->twin_servos->SetStepHook([observer, pacer](const sim::Twin& t) {
    pacer->OnStep(t.time_s());
    if (observer) observer->OnStep(t);
  });
  if (backend->link && observer) {
    serial::SerialBackend* link = backend->link;
    link->SetStateHook([observer, link](const mearm_state& s, double t) { observer->OnLink(ToLinkState(*link, s, t)); });
  }
}

void TakeLink(const TwinBackend& backend, TrialResult* out) {
  if (!backend.link) return;
  out->link = backend.link->stats();
  out->hello = backend.link->hello();
  out->last_state = backend.link->last_state();
}

}  // namespace

TrialResult RunTwinTrial(const TrialInputs& in, TrialObserver* observer, TrialControls* controls) {
  const auto wall0 = std::chrono::steady_clock::now();
  TrialResult out;
  out.config = in.config;
  out.servo_profile = in.servo_profile;
  std::unique_ptr<sim::Twin> twin = LoadCell(in.config, in.arm.model, &out.scene, in.layout ? &*in.layout : nullptr);
  out.expected_lost = CheckAdmitted(in.config, in.arm.model, *twin, out.scene);
  if (in.camera_mount) HangCamera(*in.camera_mount, in.config.camera_mount, twin.get());
  out.errors = sim::DrawErrors(in.errors, in.arm_errors.value_or(in.errors.arm), stats::DeriveSeed(in.config.seed, 1));
  out.errors.arm_index = in.arm_index;
  sim::ApplyToScene(in.errors, out.errors, twin.get());
  // The controller solves with the DH table it believes in; the physics moves the true arm.
  const kinematics::ArmModel arm = sim::BelievedArm(in.arm.model, out.errors);
  twin->SetSleep({.enabled = in.config.sleep,
                  .merge_idle_steps = in.merge_idle_steps,
                  .piles = in.sleep_piles,
                  .step_without_sleepers = in.step_without_sleepers,
                  .start_resting = in.start_resting});
  twin->SetArmPose(sim::HomePose(in.arm.model));
  TwinBackend backend = MakeBackend(in, twin.get());
  backend.twin_servos->SetMountingOffsets(out.errors.joint_offset_deg);
  backend.twin_servos->SeedServos(out.errors.servo_seed);
  const std::unique_ptr<TwinCamera> camera = MakeCamera(in, out.errors, twin.get());
  ControllerWiring wiring(in, arm, *backend.arm, *camera->frames, camera->pinhole);
  if (observer) observer->OnStart(out.scene, *twin);
  if (observer) observer->OnController(wiring.View());
  Pacer pacer(controls ? &controls->pace : nullptr);
  HookObservers(&backend, observer, &pacer);
  PhysicsJudge judge(twin.get(), in.config.trial, [observer](const RouteRecord& r, bool judged) {
    if (observer) judged ? observer->OnJudged(r) : observer->OnRoute(r);
  });
  out.sorting = wiring.Run(&judge, observer, twin.get(), controls);
  out.end = EndOf(out.sorting.end);
  out.twin = judge.Finish(wiring.options());
  out.routes = judge.records();
  out.sim_s = twin->time_s();
  out.warnings = twin->WarningCount();
  out.frames_recorded = camera->recorder ? camera->recorder->saved() : 0;
  TakeLink(backend, &out);
  out.wall_s = Seconds(wall0);
  if (observer) observer->OnEnd(out);
  return out;
}

}  // namespace mearm::trial
