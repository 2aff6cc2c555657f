#pragma once
/// @file
/// What one trial came to, on any backend.

#include <optional>
#include <string>
#include <vector>

#include "control/sorting_controller.h"
#include "protocol/protocol.h"
#include "serial/serial_backend.h"
#include "sim/error_model.h"
#include "trial/physics_judge.h"
#include "trial/route_record.h"
#include "trial/trial_config.h"

namespace mearm::trial {

/// The mirroring twin's pose at one STATE (serial).
struct MirrorSample {
  double time_s = 0.0;
  backend::ServoDegrees applied_deg{};
  std::uint8_t flags = 0;
  Eigen::Vector3d s_cm = Eigen::Vector3d::Zero();
};

/// How the trial ended.
enum class TrialEnd {
  kDone,           ///< the controller finished (nothing left, or stopped on request)
  kStopped,        ///< stopped on request after the object in hand
  kEmergencyStop,  ///< the servos stopped where they were (asked for, or Ctrl-C)
  kFailed,         ///< the link or the camera failed after the trial began: see `error`
};
std::string_view ToString(TrialEnd end);
/// How a trial ended when its controller ended so.
TrialEnd EndOf(control::EndReason reason);

struct TrialResult {
  TrialConfig config;
  std::string scene;                  ///< the cell's name ("paper12", "random(seed 5)", a file)
  std::string servo_profile;          ///< the servo model's profile (sim, hil)
  std::vector<RouteRecord> routes;
  control::SortingResult sorting;
  TrialEnd end = TrialEnd::kDone;
  std::string error;                  ///< kFailed: why; what came before is kept
  double sim_s = 0.0;                 ///< simulated seconds (sim, hil)
  double wall_s = 0.0;
  int warnings = 0;                   ///< MuJoCo's warnings (sim, hil)
  /// Objects outside the admitted area, run anyway (allow_unsortable): the
  /// ones the run expects to lose, in words.
  std::vector<std::string> expected_lost;

  // The twin (sim, hil).
  TwinSummary twin;
  sim::ErrorDraw errors;              ///< what this trial drew

  // A board (hil, serial).
  std::optional<serial::LinkStats> link;
  mearm_hello hello{};
  mearm_state last_state{};

  // The real arm (serial).
  std::vector<MirrorSample> mirror;
  std::string camera_name;
  std::string calibration_path;
  int seen_first = 0;      ///< objects in the first frame
  int left_on_table = 0;   ///< detections in the last frame
  int frames_recorded = 0;
  std::optional<int> replayed;  ///< frames in a replayed recording
  int replay_repeats = 0;       ///< times its last frame was shown again

  int Picks() const;
  int Cleared() const;  ///< picks the next frame confirmed
  /// sim, hil: every object in its bin; serial: the table empty at the end and nothing skipped.
  bool Sorted() const;
};

}  // namespace mearm::trial
