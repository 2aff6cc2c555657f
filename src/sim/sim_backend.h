#pragma once
/// @file
/// The `sim` backend: servo commands drive the twin's MuJoCo actuators
/// through the servo model; time is simulated time.

#include <functional>
#include <memory>

#include "backend/arm_backend.h"
#include "sim/servo_model.h"
#include "sim/twin.h"

namespace mearm::sim {

/// Gripper servo degrees ↔ half gap between the pads, through the claw's
/// linkage: the pads meet at 6.7°, stand 0.7 cm apart at 30° (the controller's
/// closed: 3 mm inside a 2 cm object) and 1.6 cm at 60° (the paper's open: 0.6
/// cm clear of the object each side), linear in between (models/README.md).
double GripperDegToHalfGapM(double deg);
double GripperHalfGapMToDeg(double half_gap_m);

/// The twin's pose for five servo angles (θ1..θ3 DH, pitch, gripper), deg.
ArmPose PoseFromServoDegrees(const backend::ServoDegrees& deg);

/// The paper's initial pose: θ at the model's initial pose, the gripper arm
/// up (+30°), the gripper open (60°).
ArmPose HomePose(const kinematics::ArmModel& arm);

class SimBackend : public backend::ArmBackend {
 public:
  /// Drives `twin` (not owned; it must outlive the backend).
  SimBackend(Twin* twin, const std::array<ServoParams, backend::kServoCount>& servos);

  std::string name() const override { return "sim"; }
  void Connect() override;
  void Arm(const backend::ServoDegrees& hold_deg) override;
  void Disarm() override;
  bool armed() const override { return armed_; }
  backend::ServoDegrees Send(const backend::ServoDegrees& target_deg) override;
  /// Steps the physics for dt_s, the servo model advancing every step.
  void Wait(double dt_s) override;
  backend::ServoReadback Read() const override;
  /// Freezes every servo's target where its output is now.
  void EmergencyStop() override;
  bool needs_keepalive() const override { return false; }

  Twin& twin() { return *twin_; }
  const ServoModel& servos() const { return servos_; }
  /// Each servo horn's mounting error: the joint sits at the servo's angle
  /// plus this (the real arm's calibration offsets; zero by default). The
  /// servo's own readback does not see it.
  void SetMountingOffsets(const backend::ServoDegrees& offset_deg) { offset_deg_ = offset_deg; }
  /// Seeds where each motion's servos stop within their bands (ServoModel::Seed).
  void SeedServos(std::uint64_t seed) { servos_.Seed(seed); }
  /// Called after every physics step of Wait (a video recorder, a logger).
  void SetStepHook(std::function<void(const Twin&)> hook) { step_hook_ = std::move(hook); }

 private:
  void ApplyOutputs();
  Twin* twin_;
  ServoModel servos_;
  backend::ServoDegrees offset_deg_{};
  bool connected_ = false;
  bool armed_ = false;
  std::function<void(const Twin&)> step_hook_;
};

}  // namespace mearm::sim
