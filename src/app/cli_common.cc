#include "app/cli_common.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <cstdlib>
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

namespace {

void RegisterCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  RegisterKinematicsCommands(app, global, selected);
  RegisterVisionCommands(app, global, selected);
  RegisterSortCommands(app, global, selected);
  RegisterMonteCarloCommands(app, global, selected);
  RegisterSweepCommands(app, global, selected);
  RegisterCalibrateErrorsCommands(app, global, selected);
  RegisterPickmapCommands(app, global, selected);
  RegisterCalibrateCommands(app, global, selected);
  RegisterCameraCalibrationCommands(app, global, selected);
  RegisterBoardCommands(app, global, selected);
  RegisterPanelCommands(app, global, selected);
}

// A number option's value must be finite ("nan", "inf", 1e309 refused); an
// unsigned one (a seed) must not be negative (CLI11 would wrap -1 to 2^64-1).
std::string FiniteNumber(std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && *end == '\0' && !std::isfinite(v)) return "'" + text + "' is not a finite number";
  return "";
}

std::string NotNegative(std::string& text) {
  const std::size_t at = text.find_first_not_of(" \t");
  if (at != std::string::npos && text[at] == '-') return "'" + text + "' is negative: give 0 or more";
  errno = 0;
  char* end = nullptr;
  std::strtoull(text.c_str(), &end, 10);
  if (errno == ERANGE) return "'" + text + "' is past the largest value, 18446744073709551615";
  return "";
}

std::string NotEmpty(std::string& text) {
  return text.find_first_not_of(" \t") == std::string::npos ? "an empty value: give a number" : "";
}

std::string NotEmptyText(std::string& text) { return text.empty() ? "an empty value: give one" : ""; }

void CheckNumbers(CLI::App& app) {
  for (CLI::Option* o : app.get_options()) {
    const std::string type = o->get_type_name();
    if (type.find("TEXT") != std::string::npos) o->check(CLI::Validator(NotEmptyText, "", "not empty"));
    if (type.find("FLOAT") != std::string::npos || type.find("INT") != std::string::npos) {
      o->check(CLI::Validator(NotEmpty, "", "not empty"));
    }
    if (type.find("FLOAT") != std::string::npos) o->check(CLI::Validator(FiniteNumber, "", "finite"));
    if (type.find("UINT") != std::string::npos) o->check(CLI::Validator(NotNegative, "", "not negative"));
  }
  for (CLI::App* sub : app.get_subcommands({})) CheckNumbers(*sub);
}

// The first bare word names the command: true (and one line said) when it is not one.
bool UnknownCommand(CLI::App& app, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--config") {
      ++i;
      continue;
    }
    if (arg.empty() || arg[0] == '-') continue;
    try {
      app.get_subcommand(arg);
    } catch (const CLI::OptionNotFound&) {
      std::string names;
      for (const CLI::App* s : app.get_subcommands({})) names += (names.empty() ? "" : ", ") + s->get_name();
      std::cerr << "mearm: unknown command '" << arg << "' (commands: " << names << ")\n";
      return true;
    }
    return false;
  }
  return false;
}

// CLI11's "Could not convert: --trials = nan" in words: the option, the
// value and the kind of value it takes.
std::string InWords(const CLI::App* command, const std::string& what) {
  const std::string prefix = "Could not convert: ";
  const std::size_t eq = what.find(" = ");
  if (what.rfind(prefix, 0) != 0 || eq == std::string::npos) return what;
  const std::string name = what.substr(prefix.size(), eq - prefix.size()), value = what.substr(eq + 3);
  std::string kind = "a value of its kind";
  if (command) {
    for (const CLI::Option* o : command->get_options()) {
      if (o->check_name(name)) {
        const std::string type = o->get_type_name();
        kind = type.find("UINT") != std::string::npos ? "a whole number, 0 or more"
               : type.find("INT") != std::string::npos ? "a whole number"
               : type.find("FLOAT") != std::string::npos ? "a number" : kind;
      }
    }
  }
  return name + ": '" + value + "' is not " + kind;
}

// "-inf" or "-nan" looks like an option to CLI11, which then miscounts the
// values before it: name the option it was given to instead.
std::string NonFiniteValue(int argc, const char* const* argv) {
  std::string option;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") break;  // positionals from here on: CLI11 reads "-inf" as a value there
    if (arg.rfind("--", 0) == 0) option = arg.substr(0, arg.find('='));
    std::string word = arg.substr(arg.find_first_not_of("+-") == std::string::npos ? 0 : arg.find_first_not_of("+-"));
    for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (arg[0] == '-' && (word == "inf" || word == "infinity" || word == "nan")) {
      return (option.empty() ? "a value" : option) + ": '" + arg + "' is not a finite number";
    }
  }
  return "";
}

int ParseError(CLI::App& app, const CLI::ParseError& e, int argc, const char* const* argv) {
  if (app.get_subcommands().empty() && UnknownCommand(app, argc, argv)) return Code(ExitCode::kUsage);
  std::string sub;
  const CLI::App* command = nullptr;
  for (const CLI::App* s : app.get_subcommands()) sub = " " + s->get_name(), command = s;
  const std::string non_finite = NonFiniteValue(argc, argv);
  std::cerr << "mearm" << sub << ": " << (non_finite.empty() ? InWords(command, e.what()) : non_finite) << " (see mearm"
            << sub << " --help)\n";
  return Code(ExitCode::kUsage);
}

// Runs the chosen command; every exception becomes one line and its exit code.
// What a command printed must have reached its reader: a full disk or a
// closed pipe behind stdout is a failed run, never exit 0.
int StdoutChecked(int code) {
  errno = 0;
  std::cout.flush();
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (flushed && !std::ferror(stdout) && std::cout.good()) return code;
  std::cerr << "mearm: cannot write to standard output: " << (error ? std::strerror(error) : "write failed")
            << " (a full disk, or a closed pipe?)\n";
  return code == Code(ExitCode::kOk) ? Code(ExitCode::kFailed) : code;
}

int RunSelected(const CommandBody& selected) {
  try {
    return StdoutChecked(Code(selected ? selected() : ExitCode::kUsage));
  } catch (const trial::CampaignStopped& e) {
    std::cerr << "mearm " << e.what() << "\n";
    return e.exit_code();
  } catch (const UsageError& e) {
    std::cerr << "mearm: " << e.what() << "\n";
  } catch (const trial::TrialError& e) {
    std::cerr << "mearm: " << e.what() << "\n";
  } catch (const config::ConfigError& e) {
    std::cerr << "mearm: " << e.what() << "\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "mearm: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "mearm: error: " << e.what() << "\n";
    return Code(ExitCode::kFailed);
  }
  return Code(ExitCode::kUsage);
}

}  // namespace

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
  RegisterCommands(app, global, &selected);
  CheckNumbers(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return ParseError(app, e, argc, argv);
  } catch (const UsageError& e) {  // a command's own check of its options, as they are parsed
    std::cerr << "mearm: " << e.what() << "\n";
    return Code(ExitCode::kUsage);
  }
  return RunSelected(selected);
}

void CampaignBackendArgs::Register(CLI::App* command) {
  command->add_option("--backend", backend,
                      "sim (default: the servo model) or hil (every trial through the firmware ELF in simavr, each "
                      "worker or rank with its own board)");
  command->add_option("--firmware", firmware, "--backend hil: the firmware ELF (default: the build's firmware/mearm_fw.elf)");
}

void CampaignBackendArgs::Apply(const std::string& who, trial::CampaignConfig* c) const {
  if (backend == "sim") {
    c->backend = trial::Backend::kSim;
  } else if (backend == "hil") {
    c->backend = trial::Backend::kHil;
  } else if (backend == "serial") {
    throw UsageError(who + ": --backend serial: a campaign runs on the twin: sim (the servo model) or hil (the firmware "
                     "in simavr); the real arm runs `mearm sort --backend serial`");
  } else {
    throw UsageError(who + ": --backend '" + backend + "': sim or hil");
  }
  c->firmware = firmware;
}

cluster::JobPlace PlaceInJob(const std::string& who) {
  cluster::JobPlace place;
  try {
    place = cluster::PlaceFromEnvironment();
  } catch (const std::invalid_argument& e) {
    throw UsageError(who + ": " + e.what());
  }
  if (place.ranks > 1 && !cluster::HaveMpi()) {
    throw UsageError(who + ": started by mpirun with " + std::to_string(place.ranks) +
                     " ranks, but this mearm was built without MPI: install libopenmpi-dev and openmpi-bin and build "
                     "again (README: Optional features), or run it without mpirun (--jobs for the cores)");
  }
  return place;
}

}  // namespace mearm::app
