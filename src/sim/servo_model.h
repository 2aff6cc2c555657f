#pragma once
/// @file
/// A hobby position servo as the twin's backends drive it: command
/// resolution, travel limits, speed limit, deadband and backlash. The torque
/// limit lives in the MJCF actuator (forcerange). Pure C++, no MuJoCo.
///
/// Each control tick: the target is clamped to the travel and quantised to
/// the resolution (Servo.write sends whole degrees); the horn turns toward it
/// at up to max_speed and stops once within half the deadband, and further
/// short by a draw of |N(0, stop_std_deg)| made each time it starts (where a
/// loaded servo stops varies from one motion to the next: gear friction, the
/// motor's coast); the output link follows the horn through the backlash
/// play (it moves only when the horn pushes it).

#include <array>
#include <cstdint>
#include <random>
#include <string>

#include "backend/arm_backend.h"
#include "core/name_value.h"
#include "kinematics/arm_model.h"

namespace mearm::sim {

struct ServoParams {
  double min_deg = -180.0, max_deg = 180.0;  ///< travel (the joint limits)
  double max_speed_deg_s = 360.0;            ///< no-load speed
  double resolution_deg = 0.0;               ///< 0: continuous; 1: whole degrees
  double deadband_deg = 0.0;                 ///< full width
  double backlash_deg = 0.0;                 ///< full play
  double stop_std_deg = 0.0;                 ///< σ of the further shortfall drawn at each start (0: none)
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(min_deg));
    a->Visit(MEARM_NVP(max_deg));
    a->Visit(MEARM_NVP(max_speed_deg_s));
    a->Visit(MEARM_NVP(resolution_deg));
    a->Visit(MEARM_NVP(deadband_deg));
    a->Visit(MEARM_NVP(backlash_deg));
    a->Visit(MEARM_NVP(stop_std_deg));
  }
  /// Throws std::invalid_argument naming `name` and the field.
  void Validate(const std::string& name) const;
  void Validate() const { Validate(""); }
};

/// One profile of models/mearm/servos.yaml: a servo model for each servo.
struct ServoProfile {
  std::array<ServoParams, backend::kServoCount> servos{};
  template <typename Archive>
  void Serialize(Archive* a) {
    for (int i = 0; i < backend::kServoCount; ++i) a->Visit(Nvp(backend::kServoNames[i], &servos[i]));
  }
};

class ServoModel {
 public:
  explicit ServoModel(const std::array<ServoParams, backend::kServoCount>& params);

  /// Seeds the stop draws (servo i from stream i of `seed`); the same seed
  /// and commands give the same stops. Unseeded: seed 0.
  void Seed(std::uint64_t seed);
  /// Puts every horn and output at `deg` (clamped), at rest.
  void Reset(const backend::ServoDegrees& deg);
  /// A new target for every servo; returns it clamped and quantised.
  backend::ServoDegrees SetTarget(const backend::ServoDegrees& target_deg);
  /// Moves the horns for dt_s toward the targets; returns the outputs.
  const backend::ServoDegrees& Advance(double dt_s);

  const backend::ServoDegrees& target() const { return target_; }
  const backend::ServoDegrees& horn() const { return horn_; }
  const backend::ServoDegrees& output() const { return output_; }
  const std::array<ServoParams, backend::kServoCount>& params() const { return params_; }

 private:
  double DrawHalfBand(int i);

  std::array<ServoParams, backend::kServoCount> params_;
  backend::ServoDegrees target_{}, horn_{}, output_{};
  std::array<double, backend::kServoCount> half_band_deg_{};  ///< where the current motion stops
  std::array<bool, backend::kServoCount> moving_{};
  std::array<std::mt19937_64, backend::kServoCount> stop_rng_;
};

/// The RDS3135 arm servos and MG996R gripper servos without errors: travel =
/// the joint limits, their speeds (about 0.15 s and 0.17 s per 60°),
/// continuous commands, no deadband, no backlash.
std::array<ServoParams, backend::kServoCount> NominalServos(const kinematics::ArmModel& arm);

}  // namespace mearm::sim
