#pragma once
/// @file
/// The controller's events turned into the trial's: every event goes to the
/// trial's judge first, then to its observer (with the twin's true `s` on
/// each control iteration when there is a twin).

#include "control/sorting_controller.h"
#include "sim/twin.h"
#include "trial/observer.h"

namespace mearm::trial {

class ControllerEvents : public control::SortingObserver {
 public:
  /// `judge` and `observer` may be null; `twin` (null: none) gives the true `s`.
  ControllerEvents(control::SortingObserver* judge, TrialObserver* observer, const sim::Twin* twin)
      : judge_(judge), observer_(observer), twin_(twin) {}
  void OnFrame(const cv::Mat& bgr, const std::vector<vision::Detection>& found) override;
  void OnIteration(const control::Iteration& it) override;
  void OnRouteEnd(const control::Route& r) override;
  void OnGripperDone(const control::Route& r) override;
  void OnSkip(const control::Skip& s) override;
  void OnPaused(bool paused) override;
  void OnNotice(const std::string& what) override;

 private:
  control::SortingObserver* judge_;
  TrialObserver* observer_;
  const sim::Twin* twin_;
};

}  // namespace mearm::trial
