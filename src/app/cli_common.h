#pragma once
/// @file
/// What every `mearm` subcommand shares: global options, error reporting and
/// the exit-code convention.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

#include "cluster/job_place.h"
#include "config/arm_config.h"
#include "trial/campaign.h"
#include "vision/projection.h"

namespace mearm::app {

/// Exit codes: 0 success; 1 the task ran but failed (e.g. a target could not
/// be reached); 2 bad usage or bad input (arguments, files, configuration).
enum class ExitCode : int { kOk = 0, kFailed = 1, kUsage = 2 };
constexpr int Code(ExitCode c) { return static_cast<int>(c); }

/// Bad input from the user: printed as one line, exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Options shared by all subcommands.
struct GlobalOptions {
  std::string config_path;  ///< empty: built-in defaults (= models/mearm/arm.yaml)
  /// The arm configuration, from config_path when given.
  config::ArmConfig LoadConfig() const;
};

/// A subcommand's body: returns an ExitCode. Exceptions are turned into one
/// line on stderr by RunCli.
using CommandBody = std::function<ExitCode()>;

/// Registers the kinematics commands `fk` and `ik`.
void RegisterKinematicsCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Registers `render` and `detect`.
void RegisterVisionCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Registers `sort`.
void RegisterSortCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Registers `calibrate`.
void RegisterCalibrateCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// The shipped overhead camera (scenes/table.xml), for frames without a scene.
vision::PinholeCamera ShippedOverheadCamera(int width_px, int height_px);

/// Registers `calibrate-camera`.
void RegisterCameraCalibrationCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Registers `board` (the virtual Uno).
void RegisterBoardCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Registers `panel` (it runs mearm-panel).
void RegisterPanelCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Registers `pickmap`.
void RegisterPickmapCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Registers `montecarlo` and `report`.
void RegisterMonteCarloCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);
/// This process's place in an MPI job (rank 0 of 1 without mpirun); throws
/// UsageError ("WHO: ...") for a broken launcher environment or ranks in a
/// build without MPI.
cluster::JobPlace PlaceInJob(const std::string& who);

/// The options a campaign and a sweep share beyond the campaign's own:
/// `--backend sim|hil` and `--firmware` (CampaignBackendArgs::Apply checks them).
struct CampaignBackendArgs {
  std::string backend = "sim";
  std::string firmware;
  void Register(CLI::App* command);
  /// Throws UsageError ("WHO: --backend ...") for a name that is not sim or hil.
  void Apply(const std::string& who, trial::CampaignConfig* campaign) const;
};

/// sweep.
void RegisterSweepCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// calibrate-errors.
void RegisterCalibrateErrorsCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected);

/// Parses argv and runs the chosen subcommand; returns the exit code.
int RunCli(int argc, const char* const* argv);

}  // namespace mearm::app
