#include "app/cli_common.h"

#include <iostream>

#include "trial/campaign.h"
#include "trial/run_trial.h"

namespace mearm::app {

config::ArmConfig GlobalOptions::LoadConfig() const {
  return config_path.empty() ? config::ArmConfig{} : config::LoadArmConfig(config_path);
}

vision::PinholeCamera ShippedOverheadCamera(int width_px, int height_px) {
  return vision::OverheadCamera({-0.5, 44.0, 52.0}, 32.2, width_px, height_px);
}

int RunCli(int argc, const char* const* argv) {
  CLI::App app{
      "mearm: a digital twin of a MeArm-class colour-sorting robot arm.\n"
      "Units: cm and degrees. Exit codes: 0 ok, 1 task failed, 2 bad input.",
      "mearm"};
  app.require_subcommand(1);
  GlobalOptions global;
  app.add_option("--config", global.config_path,
                 "Arm configuration (YAML); default: built-in, equal to models/mearm/arm.yaml")
      ->check(CLI::ExistingFile);
  CommandBody selected;
  RegisterKinematicsCommands(app, global, &selected);
  RegisterVisionCommands(app, global, &selected);
  RegisterSortCommands(app, global, &selected);
  RegisterMonteCarloCommands(app, global, &selected);
  RegisterCalibrateCommands(app, global, &selected);
  RegisterCameraCalibrationCommands(app, global, &selected);
  RegisterBoardCommands(app, global, &selected);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (app.get_subcommands().empty()) {
      // The first bare word names the command: say so when it is not one.
      for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--config") {
          ++i;
        } else if (!arg.empty() && arg[0] != '-') {
          try {
            app.get_subcommand(arg);
          } catch (const CLI::OptionNotFound&) {
            std::string names;
            for (const CLI::App* s : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + s->get_name();
            std::cerr << "mearm: unknown command '" << arg << "' (commands: " << names << ")\n";
            return Code(ExitCode::kUsage);
          }
          break;
        }
      }
    }
    std::string sub;
    for (const CLI::App* s : app.get_subcommands()) sub = " " + s->get_name();
    std::cerr << "mearm" << sub << ": " << e.what() << " (see mearm" << sub << " --help)\n";
    return Code(ExitCode::kUsage);
  }
  try {
    return Code(selected ? selected() : ExitCode::kUsage);
  } catch (const UsageError& e) {
    std::cerr << "mearm: " << e.what() << "\n";
    return Code(ExitCode::kUsage);
  } catch (const trial::TrialError& e) {
    std::cerr << "mearm: " << e.what() << "\n";
    return Code(ExitCode::kUsage);
  } catch (const trial::CampaignStopped& e) {
    std::cerr << "mearm " << e.what() << "\n";
    return e.exit_code();
  } catch (const config::ConfigError& e) {
    std::cerr << "mearm: " << e.what() << "\n";
    return Code(ExitCode::kUsage);
  } catch (const std::invalid_argument& e) {
    std::cerr << "mearm: " << e.what() << "\n";
    return Code(ExitCode::kUsage);
  } catch (const std::exception& e) {
    std::cerr << "mearm: error: " << e.what() << "\n";
    return Code(ExitCode::kFailed);
  }
}

}  // namespace mearm::app
