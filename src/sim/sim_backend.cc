#include "sim/sim_backend.h"

#include <algorithm>
#include <cmath>

#include "core/units.h"

namespace mearm::sim {

namespace {
// The claw's linkage: the pads meet at servo 5 = kMeetDeg and stand
// kOpenHalfGapM apart at kOpenDeg, linear between (models/README.md: the gripper).
constexpr double kOpenHalfGapM = 0.016, kOpenDeg = 60.0, kMeetDeg = 20.0 / 3.0, kMaxDeg = 90.0;  // 30° → 0.7 cm
}  // namespace

double GripperDegToHalfGapM(double deg) {
  return kOpenHalfGapM * std::max(0.0, std::clamp(deg, 0.0, kMaxDeg) - kMeetDeg) / (kOpenDeg - kMeetDeg);
}
double GripperHalfGapMToDeg(double half_gap_m) { return kMeetDeg + (kOpenDeg - kMeetDeg) * half_gap_m / kOpenHalfGapM; }

ArmPose PoseFromServoDegrees(const backend::ServoDegrees& deg) {
  ArmPose pose;
  pose.q_rad = {DegToRad(deg[backend::Servo::kBase]), DegToRad(deg[backend::Servo::kShoulder]),
                DegToRad(deg[backend::Servo::kElbow])};
  pose.gripper_pitch_rad = DegToRad(deg[backend::Servo::kGripperPitch]);
  pose.finger_half_gap_m = GripperDegToHalfGapM(deg[backend::Servo::kGripper]);
  return pose;
}

ArmPose HomePose(const kinematics::ArmModel& arm) {
  ArmPose p;
  p.q_rad = arm.initial_q_rad;
  p.gripper_pitch_rad = DegToRad(30.0);
  p.finger_half_gap_m = GripperDegToHalfGapM(60.0);
  return p;
}

SimBackend::SimBackend(Twin* twin, const std::array<ServoParams, backend::kServoCount>& servos)
    : twin_(twin), servos_(servos) {}

void SimBackend::Connect() {
  if (!twin_) throw backend::BackendError("sim backend: no twin to drive");
  connected_ = true;
}

void SimBackend::Arm(const backend::ServoDegrees& hold_deg) {
  if (!connected_) throw backend::BackendError("sim backend: Arm() before Connect()");
  servos_.Reset(hold_deg);
  armed_ = true;
  ApplyOutputs();
}

void SimBackend::Disarm() { armed_ = false; }

backend::ServoDegrees SimBackend::Send(const backend::ServoDegrees& target_deg) {
  if (!armed_) throw backend::BackendError("sim backend: Send() while disarmed: call Arm() first");
  return servos_.SetTarget(target_deg);
}

void SimBackend::ApplyOutputs() {
  backend::ServoDegrees out = servos_.output();
  for (int i = 0; i < backend::kServoCount; ++i) out[i] += offset_deg_[i];
  twin_->SetServoTargets(PoseFromServoDegrees(out));
}

void SimBackend::Wait(double dt_s) {
  const double step_s = twin_->model()->opt.timestep;
  const int steps = std::max(1, static_cast<int>(std::lround(dt_s / step_s)));
  for (int i = 0; i < steps;) {
    // While every object sleeps, two steps are taken as one (Twin::IdleStride).
    const int k = std::min(twin_->IdleStride(), steps - i);
    if (armed_) {
      for (int j = 0; j < k; ++j) servos_.Advance(step_s);
      ApplyOutputs();
    }
    twin_->Step(k);
    if (step_hook_) step_hook_(*twin_);
    i += k;
    CheckAbort();
  }
}

void SimBackend::EmergencyStop() {
  if (!armed_) return;
  const backend::ServoDegrees now = servos_.output();  // a copy: Reset writes the outputs
  servos_.Reset(now);
  ApplyOutputs();
}

backend::ServoReadback SimBackend::Read() const {
  backend::ServoReadback r;
  r.commanded_deg = servos_.target();
  const Eigen::Vector4d q = twin_->ArmJointsRad();
  for (int i = 0; i < 3; ++i) r.measured_deg[i] = RadToDeg(q[i]);
  r.measured_deg[backend::Servo::kGripperPitch] = RadToDeg(twin_->GripperPitchRad());
  r.measured_deg[backend::Servo::kGripper] = GripperHalfGapMToDeg(twin_->FingerHalfGapM());
  for (int i = 0; i < backend::kServoCount; ++i) r.measured_deg[i] -= offset_deg_[i];
  r.time_s = twin_->time_s();
  return r;
}

}  // namespace mearm::sim
