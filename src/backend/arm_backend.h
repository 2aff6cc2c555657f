#pragma once
/// @file
/// The interface between the sorting controller and an arm: the MuJoCo twin
/// (`sim`), the real firmware under simavr (`hil`) or an Arduino Uno over USB
/// (`serial`). The controller never knows which one runs (ros2_control's
/// hardware interface, LeRobot's Robot).
///
/// Life cycle: Connect() → Arm() → Send()/Wait()/Read() … → Disarm().
/// Connected but not armed: the backend talks but does not move (no pulses).

#include <array>
#include <atomic>
#include <stdexcept>
#include <string>

namespace mearm::backend {

/// The servos, in the order the paper numbers them.
enum class Servo : int {
  kBase = 0,          ///< θ1
  kShoulder = 1,      ///< θ2
  kElbow = 2,         ///< θ3
  kGripperPitch = 3,  ///< servo 4: +30° travel, −60° grip
  kGripper = 4,       ///< servo 5: 60° open, 0° closed
};
inline constexpr int kServoCount = 5;
/// A servo's place in a five-element array.
constexpr std::size_t Index(Servo s) { return static_cast<std::size_t>(s); }

/// The servos' names in files and options.
inline constexpr std::array<const char*, kServoCount> kServoNames = {"base", "shoulder", "elbow", "gripper_pitch",
                                                                     "gripper"};

/// Five servo targets or positions in degrees: θ1..θ3 as DH joint angles,
/// then the gripper pitch and the gripper opening; indexed by Servo (or 0..4).
struct ServoDegrees : std::array<double, kServoCount> {
  using std::array<double, kServoCount>::operator[];
  double& operator[](Servo s) { return (*this)[Index(s)]; }
  const double& operator[](Servo s) const { return (*this)[Index(s)]; }
};

/// A backend that cannot do what was asked (no port, no firmware, not armed).
class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Thrown out of Wait() when the abort flag was raised (an emergency stop
/// asked for from another thread or a signal handler): not a failure of the
/// backend, which is left as it was at that step.
class Aborted : public std::runtime_error {
 public:
  Aborted() : std::runtime_error("aborted: an emergency stop was asked for") {}
};

/// What the backend reports back.
struct ServoReadback {
  ServoDegrees commanded_deg{};  ///< the last targets accepted (after the backend's clamping)
  ServoDegrees measured_deg{};   ///< where the servos are, as far as the backend knows
  double time_s = 0.0;           ///< backend time (simulated or wall clock since Connect)
};

class ArmBackend {
 public:
  virtual ~ArmBackend() = default;
  /// "sim", "hil", "serial", …
  virtual std::string name() const = 0;
  /// Opens the connection. Throws BackendError with the reason and the fix.
  virtual void Connect() = 0;
  /// Starts driving the servos, holding `hold_deg` (no jump to a default).
  virtual void Arm(const ServoDegrees& hold_deg) = 0;
  /// Stops driving the servos.
  virtual void Disarm() = 0;
  virtual bool armed() const = 0;
  /// Sends targets; returns them as applied (clamped to the servo limits).
  /// Throws BackendError when not armed.
  virtual ServoDegrees Send(const ServoDegrees& target_deg) = 0;
  /// Lets dt_s pass (simulated time, or wall time on hardware). Throws
  /// Aborted, within a step or a poll of the link, once the abort flag is up.
  virtual void Wait(double dt_s) = 0;
  virtual ServoReadback Read() const = 0;
  /// Stops the servos where they are, now (the ESTOP frame on a board; the
  /// twin's servo targets frozen). The backend stays connected.
  virtual void EmergencyStop() = 0;
  /// True when the servos must be fed targets to keep holding (a board with
  /// a hold timeout): a paused trial keeps streaming them. False for the twin,
  /// whose time can stand still.
  virtual bool needs_keepalive() const = 0;

  /// A flag another thread (or a signal handler) raises to abort Wait();
  /// null: none. Not owned; it must outlive the backend's use.
  virtual void SetAbortFlag(const std::atomic<bool>* flag) { abort_ = flag; }

 protected:
  /// Throws Aborted when the abort flag is up (call it every step or poll).
  void CheckAbort() const {
    if (abort_ && abort_->load(std::memory_order_relaxed)) throw Aborted();
  }

 private:
  const std::atomic<bool>* abort_ = nullptr;
};

}  // namespace mearm::backend
