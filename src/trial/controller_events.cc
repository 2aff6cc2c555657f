#include "trial/controller_events.h"

namespace mearm::trial {

void ControllerEvents::OnFrame(const cv::Mat& bgr, const std::vector<vision::Detection>& found) {
  if (judge_) judge_->OnFrame(bgr, found);
  if (observer_) observer_->OnFrame(bgr, found);
}

void ControllerEvents::OnIteration(const control::Iteration& it) {
  if (judge_) judge_->OnIteration(it);
  if (!observer_) return;
  IterationEvent e{it, std::nullopt};
  if (twin_) e.true_s_cm = twin_->SitePositionCm("s");
  observer_->OnIteration(e);
}

void ControllerEvents::OnRouteEnd(const control::Route& r) {
  if (judge_) judge_->OnRouteEnd(r);
}

void ControllerEvents::OnGripperDone(const control::Route& r) {
  if (judge_) judge_->OnGripperDone(r);
}

void ControllerEvents::OnSkip(const control::Skip& s) {
  if (judge_) judge_->OnSkip(s);
  if (observer_) observer_->OnSkip(s);
}

void ControllerEvents::OnPaused(bool paused) {
  if (observer_) observer_->OnPaused(paused);
}

void ControllerEvents::OnNotice(const std::string& what) {
  if (observer_) observer_->OnNotice(what);
}

}  // namespace mearm::trial
