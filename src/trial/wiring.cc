#include "trial/wiring.h"

#include "trial/controller_events.h"
#include "vision/projection.h"

namespace mearm::trial {

ControllerWiring::ControllerWiring(const TrialInputs& in, const kinematics::ArmModel& arm, backend::ArmBackend& backend,
                                   backend::FrameSource& frames, const vision::PinholeCamera& pinhole)
    : pinhole_(pinhole),
      roi_px_(in.detection.roi_px),
      options_(in.sorting),
      detector_(in.detection),
      projector_([this](double u, double v, Eigen::Vector2d* xy) {
        return vision::CylinderCentreOnTable(pinhole_, u, v, options_.object_height_cm, xy);
      }),
      controller_(backend, frames, detector_, projector_, arm, in.arm.ik, options_) {}

control::SortingResult ControllerWiring::Run(control::SortingObserver* judge, TrialObserver* observer,
                                             const sim::Twin* twin, TrialControls* controls) {
  ControllerEvents events(judge, observer, twin);
  return controller_.Run(&events, controls ? &controls->supervisor : nullptr);
}

}  // namespace mearm::trial
