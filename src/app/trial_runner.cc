#include "app/trial_runner.h"

#include <chrono>

#include "capture/frame_sources.h"
#include "config/vision_config.h"
#include "sim/camera.h"
#ifdef MEARM_HAVE_HIL
#include "hil/hil_backend.h"
#endif
#include "vision/detector.h"

namespace mearm::app {

namespace {

// The judge first, then whoever reports.
class JudgeThenReport : public control::SortingObserver {
 public:
  JudgeThenReport(sim::TrialJudge* judge, TrialObserver* report) : judge_(judge), report_(report) {}
  void OnRouteEnd(const control::Route& r) override {
    judge_->OnRouteEnd(r);
    if (report_) report_->OnRoute(judge_->rows().back());
  }
  void OnGripperDone(const control::Route& r) override {
    judge_->OnGripperDone(r);
    if (report_ && r.step == control::Step::kPick && !judge_->rows().back().success) report_->OnMissedPick(r.object);
  }
  void OnSkip(const control::Skip& s) override {
    judge_->OnSkip(s);
    if (report_) report_->OnSkip(s);
  }

 private:
  sim::TrialJudge* judge_;
  TrialObserver* report_;
};

}  // namespace

TrialOutcome RunTrial(sim::Twin& twin, const TrialSetup& setup, TrialObserver* observer,
                      const std::function<void(sim::SimBackend&, sim::RenderedCamera&)>& prepare) {
  const auto wall0 = std::chrono::steady_clock::now();
  const kinematics::ArmModel& true_arm = setup.arm->model;
  const sim::ErrorDraw errors = sim::DrawErrors(setup.errors, setup.error_seed);
  sim::ApplyToScene(setup.errors, errors, &twin);
  // The controller solves with the DH table it believes in; the physics moves the true arm.
  const kinematics::ArmModel arm = sim::BelievedArm(true_arm, errors);
  twin.SetSleep({.enabled = setup.sleep});
  twin.SetArmPose(sim::HomePose(true_arm));
  sim::SimBackend sim_backend(&twin, setup.servos);
  backend::ArmBackend* arm_backend = &sim_backend;
  sim::SimBackend* twin_servos = &sim_backend;
#ifdef MEARM_HAVE_HIL
  std::unique_ptr<hil::HilBackend> hil;
  if (setup.backend == "hil") {
    hil = std::make_unique<hil::HilBackend>(
        setup.firmware_elf.empty() ? hil::DefaultFirmwareElf() : setup.firmware_elf, &twin, setup.servos,
        setup.servo_calibration);
    arm_backend = hil.get();
    twin_servos = hil->rig().twin_backend();
  }
#endif
  if (setup.backend != "sim" && arm_backend == &sim_backend) {
    throw backend::BackendError("backend '" + setup.backend + "' is not in this build (hil needs gcc-avr and libsimavr-dev)");
  }
  twin_servos->SetMountingOffsets(errors.joint_offset_deg);
  sim::RenderedCamera camera(&twin);
  camera.SetPixelNoise(errors.pixel_noise_std, errors.pixel_noise_seed);
  const vision::Detector detector(setup.profile);
  const vision::PinholeCamera pinhole = sim::BelievedCamera(
      setup.calibration ? *setup.calibration : sim::CameraFromModel(twin.model(), twin.data(), "overhead", 640, 480),
      errors);
  const control::SortingOptions options;
  backend::FrameSource* frames = &camera;
  std::unique_ptr<capture::RecordingSource> recorder;
  if (!setup.record_frames_dir.empty()) {
    recorder = std::make_unique<capture::RecordingSource>(&camera, setup.record_frames_dir);
    config::SaveCameraCalibration(pinhole, setup.record_frames_dir + "/calibration.yaml");
    frames = recorder.get();
  }
  control::SortingController controller(
      *arm_backend, *frames, detector,
      [&](double u, double v, Eigen::Vector2d* xy) {
        return vision::CylinderCentreOnTable(pinhole, u, v, options.object_height_cm, xy);
      },
      arm, setup.arm->ik, options);
  if (prepare) prepare(*twin_servos, camera);
  sim::TrialJudge judge(&twin, setup.trial);
  JudgeThenReport report(&judge, observer);
  TrialOutcome out;
  out.errors = errors;
  out.result = controller.Run(&report);
  out.summary = judge.Finish(options);
  out.rows = judge.rows();
  out.sim_s = twin.time_s();
  out.warnings = twin.WarningCount();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
#ifdef MEARM_HAVE_HIL
  if (hil) out.link = hil->link().stats();
#endif
  return out;
}

bool HaveHilBackend() {
#ifdef MEARM_HAVE_HIL
  return true;
#else
  return false;
#endif
}

}  // namespace mearm::app
