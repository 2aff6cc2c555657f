#pragma once
/// @file
/// One sorting trial on a loaded twin, judged by its physics: what
/// `mearm sort` runs once and `mearm montecarlo` runs per trial.

#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "config/arm_config.h"
#include "control/sorting_controller.h"
#include "serial/serial_backend.h"
#include "sim/error_model.h"
#include "sim/render/rendered_camera.h"
#include "sim/servo_model.h"
#include "sim/sim_backend.h"
#include "sim/trial_judge.h"
#include "vision/color_profile.h"
#include "vision/projection.h"

namespace mearm::app {

struct TrialSetup {
  const config::ArmConfig* arm = nullptr;
  std::array<sim::ServoParams, backend::kServoCount> servos{};
  vision::DetectionProfile profile;
  std::optional<vision::PinholeCamera> calibration;  ///< default: the scene's overhead camera
  bool sleep = true;
  int trial = 0;
  /// The error model (servos come from `servos`: load its servo_profile) and
  /// the seed this trial draws its errors from.
  sim::ErrorModel errors;
  std::uint64_t error_seed = 0;
  /// "sim": the servo model drives the twin. "hil": the controller talks to
  /// the firmware ELF in simavr over a pty, and its pulses drive the twin.
  std::string backend = "sim";
  std::string firmware_elf;  ///< "hil": default the build's firmware/mearm_fw.elf
  /// "hil": degrees ↔ pulse per joint (models/mearm/servo_calibration.yaml).
  std::array<serial::JointCalibration, backend::kServoCount> servo_calibration = serial::DefaultCalibration();
  /// When set: every frame the controller sees saved there (frame_NNNN.png)
  /// with the calibration it projected with (calibration.yaml), a folder
  /// that `--camera` replays.
  std::string record_frames_dir;
};

/// True when this build has `--backend hil` (the firmware and simavr were found).
bool HaveHilBackend();

/// What a trial reports as it goes (the console progress).
struct TrialObserver {
  virtual ~TrialObserver() = default;
  virtual void OnRoute(const sim::RouteRow&) {}
  virtual void OnMissedPick(int /*object*/) {}
  virtual void OnSkip(const control::Skip&) {}
};

struct TrialOutcome {
  std::vector<sim::RouteRow> rows;
  sim::TrialSummary summary;
  control::SortingResult result;
  double sim_s = 0.0, wall_s = 0.0;
  int warnings = 0;
  sim::ErrorDraw errors;  ///< what this trial drew
  /// hil: what the serial link saw (round trips in simulated time).
  std::optional<serial::LinkStats> link;
};

/// Runs the controller on `twin` (arm put at home first) with the sim backend
/// and the rendered overhead camera, after drawing the trial's errors and
/// applying them (to the twin's lights and colours too: one trial a twin). `prepare` runs before the controller
/// (to hook a video recorder on the backend, say).
TrialOutcome RunTrial(sim::Twin& twin, const TrialSetup& setup, TrialObserver* observer = nullptr,
                      const std::function<void(sim::SimBackend&, sim::RenderedCamera&)>& prepare = {});

}  // namespace mearm::app
