#pragma once
/// @file
/// The one controller wiring every backend shares: the detector, the
/// projection of a blob's centroid onto the table through the camera the
/// pipeline believes in, the sorting controller, and its events to the
/// trial's judge and observer.

#include "backend/arm_backend.h"
#include "backend/frame_source.h"
#include "control/sorting_controller.h"
#include "sim/twin.h"
#include "trial/observer.h"
#include "trial/run_trial.h"
#include "vision/detector.h"

namespace mearm::trial {

class ControllerWiring {
 public:
  /// `arm` is the DH table the controller solves with (the errors' belief on
  /// the twin); `pinhole` the camera it projects with.
  ControllerWiring(const TrialInputs& in, const kinematics::ArmModel& arm, backend::ArmBackend& backend,
                   backend::FrameSource& frames, const vision::PinholeCamera& pinhole);
  const control::SortingController::Projector& projector() const { return projector_; }
  const control::SortingOptions& options() const { return options_; }
  /// What observers are told of how the controller sees the table.
  ControllerView View() const { return {projector_, pinhole_, roi_px_, options_}; }
  /// Runs the controller: its events to `judge` first, then to `observer`
  /// (with the twin's true `s` when `twin` is given); controls when given.
  control::SortingResult Run(control::SortingObserver* judge, TrialObserver* observer, const sim::Twin* twin,
                             TrialControls* controls);

 private:
  const vision::PinholeCamera pinhole_;
  const std::optional<cv::Rect> roi_px_;
  const control::SortingOptions options_;
  const vision::Detector detector_;
  const control::SortingController::Projector projector_;
  control::SortingController controller_;
};

}  // namespace mearm::trial
