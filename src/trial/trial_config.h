#pragma once
/// @file
/// Everything one sorting trial needs, as one value that reads from and
/// writes to YAML: the cell (a scene or a layout), the backend, the servo and
/// error profiles, the camera, the seeds, recording. Paths left empty mean
/// the shipped files (models/mearm/…); every path is read and every value
/// checked before a trial starts (LoadTrialInputs).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "config/archive.h"

namespace mearm::trial {

/// Where the servo commands go.
enum class Backend {
  kSim,     ///< the servo model drives the twin
  kHil,     ///< the firmware ELF in simavr over a pty drives the twin
  kSerial,  ///< the Uno on a serial port; the table seen by a camera
};
std::string_view ToString(Backend backend);
const std::array<std::pair<Backend, const char*>, 3>& EnumNames(Backend);

/// The most objects of each colour a random layout draws: 90 in all, about
/// what the camera's view holds at the layouts' spacing (README: the workspace).
inline constexpr int kMaxPerColor = 30;

struct TrialConfig {
  // The cell (sim and hil; under serial, a cell for the mirroring twin).
  std::string scene;   ///< "paper12" (the default), "random" (a layout from `seed`) or an MJCF file
  std::string layout;  ///< a layout JSON instead of a scene
  /// The trial's seed: the random layout, and stream 1 of it the errors
  /// (trial i of a campaign has seed DeriveSeed(campaign seed, i)).
  std::uint64_t seed = 1;
  int trial = 0;  ///< its number in a campaign (routes.csv's first column)
  /// Where scene "random" draws: "admitted" (the whole admitted area) or
  /// "paper" (the old box [−11, 17] × [32, 57] cm, for comparison).
  std::string area = "admitted";
  /// Scene "random": objects of each colour (4: the paper's 12), 1..kMaxPerColor.
  int per_color = 4;

  Backend backend = Backend::kSim;
  std::string arm_config;         ///< "": the built-in arm (= models/mearm/arm.yaml)
  std::string servo_file;         ///< "": models/mearm/servos.yaml
  std::string servo_profile;      ///< "": the error profile's
  std::string errors_file;        ///< "": models/mearm/errors.yaml
  std::string errors = "nominal";  ///< error profile
  /// 0: the error profile's own arm. Else the arm sim::DrawArm draws around
  /// it from this seed: a campaign's drawn arm (`--arms K`), its arms.csv seed.
  std::uint64_t arm_seed = 0;
  std::string detection = "default";  ///< detection profile: default, paper, or a YAML file
  std::string calibration;        ///< camera calibration YAML ("": the scene's camera; serial: required)
  /// A camera mount YAML (sim/camera.h): the twin's overhead camera hung
  /// there ("": where the scene hangs it). Admission and random layouts stay
  /// the scene camera's; the controller's calibration follows the mount.
  std::string camera_mount;
  bool sleep = true;              ///< resting objects sleep (off: every object in the solver always)
  /// Run a cell with objects outside the admitted area (sim/workspace.h), a
  /// test of a failure: the result names the objects it expects to lose.
  bool allow_unsortable = false;

  // hil and serial.
  std::string firmware;           ///< hil: the ELF ("": the build's)
  std::string servo_calibration;  ///< "": models/mearm/servo_calibration.yaml
  // serial.
  std::string port;    ///< the board's port, or a `mearm board` pty
  std::string camera;  ///< a V4L2 camera, a video, an image, or a folder of recorded frames

  std::string record_frames;  ///< "": none; else every frame the controller sees, and its calibration

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(MEARM_NVP(scene));
    a->Visit(MEARM_NVP(layout));
    a->Visit(MEARM_NVP(seed));
    a->Visit(MEARM_NVP(trial));
    a->Visit(MEARM_NVP(area));
    a->Visit(MEARM_NVP(per_color));
    a->Visit(MEARM_NVP(backend));
    a->Visit(MEARM_NVP(arm_config));
    a->Visit(MEARM_NVP(servo_file));
    a->Visit(MEARM_NVP(servo_profile));
    a->Visit(MEARM_NVP(errors_file));
    a->Visit(MEARM_NVP(errors));
    a->Visit(MEARM_NVP(arm_seed));
    a->Visit(MEARM_NVP(detection));
    a->Visit(MEARM_NVP(calibration));
    a->Visit(MEARM_NVP(camera_mount));
    a->Visit(MEARM_NVP(sleep));
    a->Visit(MEARM_NVP(allow_unsortable));
    a->Visit(MEARM_NVP(firmware));
    a->Visit(MEARM_NVP(servo_calibration));
    a->Visit(MEARM_NVP(port));
    a->Visit(MEARM_NVP(camera));
    a->Visit(MEARM_NVP(record_frames));
  }

  /// Refuses what cannot go together, one line naming the option and why
  /// (std::invalid_argument): a scene and a layout; options the backend
  /// cannot use (a port or camera on the twin, errors or a firmware on the
  /// real arm); a serial backend without a port or a camera.
  void Validate() const;
};

/// Reads a trial file (unknown keys and bad values are errors naming the
/// line). Throws config::ConfigError.
TrialConfig LoadTrialConfig(const std::string& path);
/// The config as YAML (what LoadTrialConfig reads back).
std::string TrialConfigYaml(const TrialConfig& config);

}  // namespace mearm::trial
