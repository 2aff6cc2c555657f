// `mearm calibrate`: moves one joint at a time through a range of angles,
// the others held mid-travel, and prints angle → pulse → where it went, so
// that the degrees ↔ pulse table of a real arm can be measured and checked.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include "app/cli_common.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "config/paths.h"
#include "trial/model_files.h"
#include "trial/run_trial.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#ifdef MEARM_HAVE_HIL
#include "hil/hil_backend.h"
#endif

namespace mearm::app {

namespace {

struct CalibrateArgs {
  std::string backend = "hil";
  std::string port;
  std::string joint = "base";
  std::string calibration;
  std::string out;
  double from_deg = 0, to_deg = 0, step_deg = 10, dwell_s = 1.0;
  bool range_given = false;
};

// The arm a joint is calibrated on: the firmware in simavr moving a twin
// (hil), or a board on a port (serial).
struct CalibrationArm {
  std::unique_ptr<sim::Twin> twin;
  std::unique_ptr<backend::ArmBackend> arm;
  sim::SimBackend* twin_servos = nullptr;  ///< hil: the twin's servos, moved by the pulses
};

CalibrationArm OpenArm(const CalibrateArgs& a, const config::ArmConfig& cfg,
                       const std::array<sim::ServoParams, backend::kServoCount>& servos,
                       const std::array<serial::JointCalibration, backend::kServoCount>& cal,
                       const backend::ServoDegrees& hold) {
  CalibrationArm r;
  if (a.backend == "hil") {
#ifdef MEARM_HAVE_HIL
    r.twin = sim::LoadLayoutScene(sim::Layout{}, "calibrate");
    sim::ArmPose p = sim::HomePose(cfg.model);
    for (int i = 0; i < 3; ++i) p.q_rad[i] = DegToRad(hold[i]);
    r.twin->SetArmPose(p);
    auto hil = std::make_unique<hil::HilBackend>(hil::DefaultFirmwareElf(), r.twin.get(), servos, cal);
    r.twin_servos = hil->rig().twin_backend();
    r.arm = std::move(hil);
#else
    (void)cfg, (void)servos, (void)hold;
    throw UsageError("calibrate: --backend hil is not in this build: install gcc-avr, avr-libc and libsimavr-dev");
#endif
  } else if (a.backend == "serial") {
    if (a.port.empty()) throw UsageError("calibrate: --backend serial needs --port (e.g. /dev/ttyACM0)");
    try {
      trial::CheckPort(a.port);
    } catch (const trial::TrialError& e) {
      throw UsageError(std::string("calibrate: --") + e.what());
    }
    r.arm = std::make_unique<serial::SerialBackend>(a.port, cal);
  } else {
    throw UsageError("calibrate: --backend '" + a.backend + "': hil or serial");
  }
  return r;
}

ExitCode RunCalibrate(const GlobalOptions& global, const CalibrateArgs& a) {
  int joint = -1;
  for (int i = 0; i < backend::kServoCount; ++i) joint = a.joint == backend::kServoNames[i] ? i : joint;
  if (joint < 0) throw UsageError("calibrate: --joint '" + a.joint + "': one of base, shoulder, elbow, gripper_pitch, gripper");
  if (!(a.step_deg >= 0.1 && a.step_deg <= 180)) {
    throw UsageError("calibrate: --step " + std::to_string(a.step_deg) + " must be in [0.1, 180] deg (the servos resolve ~0.1 deg)");
  }
  if (!(a.dwell_s > 0 && a.dwell_s <= 10)) {
    throw UsageError("calibrate: --dwell " + std::to_string(a.dwell_s) + " must be in (0, 10] s (a servo settles in < 1 s)");
  }
  if (!a.out.empty()) io::CheckWritableFile(a.out, "calibrate: --out");
  const auto cal =
      trial::LoadServoCalibration(a.calibration.empty() ? config::ShippedServoCalibrationPath() : a.calibration);
  const config::ArmConfig cfg = global.LoadConfig();
  const auto servos = sim::NominalServos(cfg.model);
  // Every joint mid-travel; the one calibrated through its travel (or --from/--to).
  backend::ServoDegrees hold{};
  for (int i = 0; i < backend::kServoCount; ++i) hold[i] = cal[static_cast<std::size_t>(i)].center_deg;
  const double from = a.range_given ? a.from_deg : servos[joint].min_deg;
  const double to = a.range_given ? a.to_deg : servos[joint].max_deg;
  for (const double deg : {from, to}) {
    if (deg < servos[joint].min_deg - 1e-9 || deg > servos[joint].max_deg + 1e-9) {
      throw UsageError("calibrate: --from/--to " + std::to_string(deg) + " deg is outside " + a.joint + "'s travel [" +
                       std::to_string(servos[joint].min_deg) + ", " + std::to_string(servos[joint].max_deg) + "] deg");
    }
  }

  CalibrationArm rig = OpenArm(a, cfg, servos, cal, hold);
  backend::ArmBackend* arm = rig.arm.get();
  sim::SimBackend* twin_servos = rig.twin_servos;
  arm->Connect();
  arm->Arm(hold);
  arm->Wait(a.dwell_s);
  std::string csv = "joint,command_deg,pulse_us,applied_deg,measured_deg\n";
  std::printf("%s: %s from %.1f to %.1f deg, %.1f deg steps, %.1f s each (the others at mid-travel)\n", a.backend.c_str(),
              a.joint.c_str(), from, to, a.step_deg, a.dwell_s);
  std::printf("%10s %10s %12s %12s\n", "command", "pulse_us", "applied_deg", twin_servos ? "twin_deg" : "board_deg");
  const double dir = to >= from ? 1 : -1;
  for (double deg = from; dir * (to - deg) >= -1e-9; deg += dir * a.step_deg) {
    backend::ServoDegrees target = hold;
    target[joint] = deg;
    const backend::ServoDegrees applied = arm->Send(target);
    arm->Wait(a.dwell_s);
    const double measured = twin_servos ? twin_servos->Read().measured_deg[joint] : arm->Read().measured_deg[joint];
    const double us = cal[static_cast<std::size_t>(joint)].ToUs(applied[joint]);
    std::printf("%10.1f %10.0f %12.2f %12.2f\n", deg, us, applied[joint], measured);
    char row[160];
    std::snprintf(row, sizeof row, "%s,%.6g,%.6g,%.6g,%.6g\n", a.joint.c_str(), deg, us, applied[joint], measured);
    csv += row;
  }
  arm->Disarm();
  if (!a.out.empty()) io::WriteFileAtomically(a.out, csv);
  std::printf("Note where the real horn points at each step; fit center_us, us_per_deg and direction for '%s' in a copy "
              "of models/mearm/servo_calibration.yaml, and pass it with --servo-calibration.\n",
              a.joint.c_str());
  return ExitCode::kOk;
}

}  // namespace

void RegisterCalibrateCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto a = std::make_shared<CalibrateArgs>();
  CLI::App* c = app.add_subcommand("calibrate", "Move one joint at a time through its travel and print angle -> pulse -> "
                                                "where it went (to fit the degrees <-> pulse table)");
  c->add_option("--backend", a->backend, "hil (default: the firmware in simavr, the twin follows) or serial");
  c->add_option("--port", a->port, "--backend serial: the board's port, e.g. /dev/ttyACM0");
  c->add_option("--joint", a->joint, "base (default), shoulder, elbow, gripper_pitch or gripper");
  c->add_option("--from", a->from_deg, "First angle, deg (default: the joint's travel)");
  c->add_option("--to", a->to_deg, "Last angle, deg");
  c->add_option("--step", a->step_deg, "Step, deg (default 10)");
  c->add_option("--dwell", a->dwell_s, "Hold each angle this long, s (default 1)");
  c->add_option("--servo-calibration", a->calibration, "The table to start from (default models/mearm/servo_calibration.yaml)");
  c->add_option("--out", a->out, "Also write the table as CSV");
  c->callback([a, c, &global, selected] {
    a->range_given = c->count("--from") > 0 || c->count("--to") > 0;
    if (a->range_given && (c->count("--from") == 0 || c->count("--to") == 0)) {
      throw UsageError("calibrate: give both --from and --to, or neither");
    }
    *selected = [a, &global] { return RunCalibrate(global, *a); };
  });
}

}  // namespace mearm::app
