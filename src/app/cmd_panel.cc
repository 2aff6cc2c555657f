// `mearm panel`: the control panel. It is its own program, mearm-panel, beside
// this one: MuJoCo 2.2.2 takes one GL platform a process, and `mearm`
// renders through OSMesa while the panel's window needs GLX. This command
// hands its options over to it.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "app/cli_common.h"

namespace mearm::app {

namespace {

ExitCode RunPanel(const std::vector<std::string>& args) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string panel = (ec ? std::filesystem::path("mearm-panel") : self.parent_path() / "mearm-panel").string();
  if (!std::filesystem::exists(panel, ec)) {
    throw UsageError("panel: " + panel + " is not built: install libimgui-dev and libglfw3-dev (tools/setup.sh deps), "
                     "then rebuild");
  }
  std::vector<std::string> argv_strings = {panel};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(panel.c_str(), argv.data());
  throw UsageError("panel: cannot start " + panel + ": " + std::strerror(errno));
}

}  // namespace

void RegisterPanelCommands(CLI::App& app, const GlobalOptions& /*global*/, CommandBody* selected) {
  CLI::App* panel = app.add_subcommand(
      "panel", "The control panel in a window (camera, detections, twin, routes; Connect, Start, Pause, Stop, ESTOP): "
               "runs mearm-panel with these options (mearm panel --help-panel lists them)");
  panel->prefix_command();
  panel->allow_extras();
  panel->callback([panel, selected] {
    std::vector<std::string> rest = panel->remaining();
    for (std::string& a : rest) a = a == "--help-panel" ? "--help" : a;
    *selected = [rest] { return RunPanel(rest); };
  });
}

}  // namespace mearm::app
