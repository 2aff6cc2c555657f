#include "app/progress.h"

#include <cstdio>
#include <string>

namespace mearm::app {

std::string SkipLine(const control::Skip& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "  skipped %s at (%.2f, %.2f) cm: ", s.color.c_str(), s.xy_cm.x(), s.xy_cm.y());
  return buf + s.reason + "\n";
}

void TrialProgress::OnRoute(const trial::RouteRecord& row) {
  const control::Route& r = row.route;
  const std::string step(control::ToString(r.step));
  char buf[240];
  if (backend_ == trial::Backend::kSerial) {
    std::snprintf(buf, sizeof buf,
                  "  object %2d %-5s %-5s -> (%6.2f, %6.2f, %5.2f) cm  %2d it  commanded |e| %.3f cm, applied |e| %.3f cm\n",
                  r.object, r.color.c_str(), step.c_str(), r.target_cm.x(), r.target_cm.y(), r.target_cm.z(),
                  r.iterations, (row.commanded_cm - r.target_cm).norm(), (row.applied_cm - r.target_cm).norm());
  } else {
    std::snprintf(buf, sizeof buf, "  object %2d %-5s %-5s -> (%6.2f, %6.2f, %5.2f) cm  %2d it  |e| %.3f cm\n", r.object,
                  r.color.c_str(), step.c_str(), r.target_cm.x(), r.target_cm.y(), r.target_cm.z(), r.iterations,
                  row.err_cm.norm());
  }
  out_ << buf << std::flush;
}

void TrialProgress::OnJudged(const trial::RouteRecord& r) {
  if (!r.is_pick()) return;
  if (r.success && !*r.success) out_ << "  object " << r.route.object << ": not picked\n";
  if (r.cleared && !*r.cleared) out_ << "  object " << r.route.object << ": still on the table in the next frame\n";
}

void TrialProgress::OnSkip(const control::Skip& s) { out_ << SkipLine(s); }

void TrialProgress::OnNotice(const std::string& what) { out_ << "  " << what << "\n"; }

void CampaignProgressBar::Update(int done, int total, int resumed_from, double elapsed_s) {
  const int width = 30;
  const int filled = total ? width * done / total : width;
  const int ran = done - resumed_from;
  const double eta_s = ran > 0 ? elapsed_s / ran * (total - done) : 0.0;
  const int decile = total ? 10 * done / total : 10;
  if (!terminal_ && done < total && decile == last_decile_ && elapsed_s - last_log_s_ < 30.0) return;
  last_decile_ = decile;
  last_log_s_ = elapsed_s;
  std::fprintf(stderr, "%s[%s%s] %d/%d trials  %.0f s  ETA %.0f s %s", terminal_ ? "\r" : "",
               std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done, total, elapsed_s, eta_s,
               terminal_ && done < total ? "" : "\n");
  std::fflush(stderr);
}

}  // namespace mearm::app
