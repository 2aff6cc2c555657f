#pragma once
/// @file
/// One sorting trial on the real cell: the controller drives the Uno over
/// the serial backend and sees the table through a camera (or replays
/// recorded frames). No physics judges it: each route reports where the
/// commanded joints and the pulses the firmware applied put `s` (the arm's
/// DH table), the camera's next frame says whether a picked object left the
/// table, and the twin can mirror the arm from the firmware's STATE reports.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "backend/frame_source.h"
#include "config/arm_config.h"
#include "control/sorting_controller.h"
#include "serial/serial_backend.h"
#include "sim/twin.h"
#include "vision/color_profile.h"
#include "vision/projection.h"

namespace mearm::app {

struct HardwareSetup {
  const config::ArmConfig* arm = nullptr;
  std::string port;                         ///< /dev/ttyACM0, or a virtual board's pty
  backend::FrameSource* camera = nullptr;   ///< not owned
  vision::PinholeCamera calibration;        ///< the camera the pixels are projected with
  vision::DetectionProfile profile;
  std::array<serial::JointCalibration, backend::kServoCount> servo_calibration = serial::DefaultCalibration();
  serial::SerialOptions link;
  sim::Twin* mirror = nullptr;  ///< when set, posed from every STATE (not owned)
};

struct HardwareRouteRow {
  control::Route route;
  backend::ServoDegrees commanded_deg{};    ///< the last targets the firmware acknowledged
  backend::ServoDegrees applied_deg{};      ///< the pulses STATE last reported, in degrees
  Eigen::Vector3d commanded_cm = Eigen::Vector3d::Zero();  ///< `s` by FK of commanded_deg
  Eigen::Vector3d applied_cm = Eigen::Vector3d::Zero();    ///< `s` by FK of applied_deg
  std::optional<Eigen::Vector3d> twin_cm;  ///< `s` of the mirroring twin
  /// Picks: 1 when the next frame shows no object of the colour within
  /// control::kSameObjectCm of the pick, 0 when it still does; −1 for places.
  int cleared = -1;
};

/// The mirroring twin's pose at one STATE.
struct MirrorSample {
  double time_s = 0.0;
  backend::ServoDegrees applied_deg{};
  std::uint8_t flags = 0;
  Eigen::Vector3d s_cm = Eigen::Vector3d::Zero();
};

struct HardwareOutcome {
  std::vector<HardwareRouteRow> rows;
  control::SortingResult result;
  int seen_first = 0;      ///< objects in the first frame
  int left_on_table = 0;   ///< detections in the last frame
  serial::LinkStats link;
  mearm_hello hello{};
  mearm_state last_state{};
  std::vector<MirrorSample> mirror;
  double wall_s = 0.0;
  bool interrupted = false;  ///< Ctrl-C: ESTOP was sent
  /// The link or the camera failed after the trial had begun (a board
  /// unplugged): why. What came before is kept.
  std::string error;

  int Picks() const { return Count([](const HardwareRouteRow& r) { return r.route.step == control::Step::kPick; }); }
  /// Picks the next frame confirmed.
  int Cleared() const { return Count([](const HardwareRouteRow& r) { return r.cleared == 1; }); }

 private:
  template <class Pred>
  int Count(Pred pred) const {
    int n = 0;
    for (const HardwareRouteRow& r : rows) n += pred(r) ? 1 : 0;
    return n;
  }
};

struct HardwareObserver {
  virtual ~HardwareObserver() = default;
  virtual void OnRoute(const HardwareRouteRow&) {}
  virtual void OnCleared(const HardwareRouteRow&) {}
  virtual void OnSkip(const control::Skip&) {}
};

/// Runs the trial. SIGINT/SIGTERM while it runs send ESTOP (pulses stop) and
/// end it with `interrupted`. Throws BackendError (serial or camera) with the
/// reason when it fails before the first route or STATE; later, the outcome
/// keeps what came before and says why in `error`.
HardwareOutcome RunHardwareTrial(const HardwareSetup& setup, HardwareObserver* observer = nullptr);

/// routes.csv of a hardware trial: header and one line per row.
std::string HardwareRoutesCsvHeader();
std::string HardwareRoutesCsvLine(const HardwareRouteRow& row);

}  // namespace mearm::app
