#pragma once
/// @file
/// The panel's trial: `mearm sort` in a child process, serving its events
/// on a pipe (trial/event_stream.h) into a PanelModel and taking commands
/// on another. The child renders its camera through OSMesa as every batch
/// trial does, so the window's process keeps GLX alone (MuJoCo 2.2.2 takes
/// one GL platform a process), and a trial that dies leaves the window up.

#include <sys/types.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "panel/panel_model.h"

namespace mearm::panel {

class TrialProcess {
 public:
  explicit TrialProcess(PanelModel* model) : model_(model) {}
  /// Stops a trial still running (ESTOP, then its exit awaited).
  ~TrialProcess();
  TrialProcess(const TrialProcess&) = delete;
  TrialProcess& operator=(const TrialProcess&) = delete;

  /// Starts `mearm sort <sort_args> --events-fd 3 --commands-fd 4
  /// --start-paused`; false, with the reason in output(), when it cannot.
  bool Start(const std::string& mearm, const std::vector<std::string>& sort_args);
  /// Environment variables the trial does not inherit (the panel's own GL settings).
  void DropFromEnvironment(std::string name) { dropped_env_.push_back(std::move(name)); }
  /// One command line (pause, resume, estop, pick X Y, ...); dropped when
  /// no trial runs.
  void Send(const std::string& command);
  bool running() const { return running_.load(); }
  /// The child's exit status once it has exited (128 + N: killed by signal N).
  std::optional<int> exit_status() const;
  /// What it printed (stdout and stderr), the latest last.
  std::vector<std::string> output() const;
  /// Its last line on stderr (a bad option's one line), "" when none.
  std::string last_error() const;
  /// ESTOP, the commands' pipe closed, the exit awaited up to `timeout_s`,
  /// then SIGKILL.
  void Close(double timeout_s = 15.0);

 private:
  void ReadEvents(int fd);
  void ReadOutput(int out_fd, int err_fd);
  void Reap();
  void Line(const std::string& line, bool is_error);

  PanelModel* model_;
  std::vector<std::string> dropped_env_;
  pid_t pid_ = -1;
  int commands_fd_ = -1;
  std::atomic<bool> running_{false};
  std::thread events_, output_;
  mutable std::mutex mutex_;
  std::optional<int> exit_status_;
  std::vector<std::string> output_lines_;
  std::string last_error_;
};

/// The `mearm` beside the running program (/proc/self/exe's folder).
std::string MearmBesideMe();

}  // namespace mearm::panel
