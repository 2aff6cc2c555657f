#pragma once
/// @file
/// The console's view of a trial: a line per route, a missed pick, a skip,
/// a notice (on stdout, or stderr when stdout carries JSON); and a
/// campaign's progress bar (redrawn in place on a terminal; in a log, a line
/// every 10% or every 30 s).

#include <chrono>
#include <ostream>

#include "trial/observer.h"
#include "trial/trial_config.h"

namespace mearm::app {

class TrialProgress : public trial::TrialObserver {
 public:
  TrialProgress(std::ostream& out, trial::Backend backend) : out_(out), backend_(backend) {}
  void OnRoute(const trial::RouteRecord& r) override;
  void OnJudged(const trial::RouteRecord& r) override;
  void OnSkip(const control::Skip& s) override;
  void OnNotice(const std::string& what) override;

 private:
  std::ostream& out_;
  trial::Backend backend_;
};

/// "  skipped red at (1.00, 45.00) cm: reason\n".
std::string SkipLine(const control::Skip& s);

/// A campaign's progress on stderr, with its ETA.
class CampaignProgressBar {
 public:
  /// `terminal`: redraw one line in place (stderr is a TTY); else log lines.
  explicit CampaignProgressBar(bool terminal) : terminal_(terminal) {}
  void Update(int done, int total, int resumed_from, double elapsed_s);

 private:
  bool terminal_;
  int last_decile_ = -1;
  double last_log_s_ = -1e9;
};

}  // namespace mearm::app
