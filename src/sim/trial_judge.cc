#include "sim/trial_judge.h"

#include <cmath>
#include <cstdio>

namespace mearm::sim {

TrialJudge::TrialJudge(Twin* twin, int trial, double bin_half_width_cm)
    : twin_(twin), trial_(trial), bin_half_cm_(bin_half_width_cm) {}

int TrialJudge::NearestObject(const Eigen::Vector2d& xy) const {
  const auto objects = twin_->Objects();
  int best = -1;
  double best_d = 1e18;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const double d = (objects[i].p_B_cm.head<2>() - xy).norm();
    if (d < best_d) best_d = d, best = static_cast<int>(i);
  }
  return best;
}

void TrialJudge::OnRouteEnd(const control::Route& route) {
  RouteRow row;
  row.trial = trial_;
  row.route = route;
  row.ee_cm = twin_->SitePositionCm("s");
  row.cmd_err_xyz_cm = (row.ee_cm - route.target_cm).norm();
  row.err_cm = row.ee_cm - route.target_cm;
  if (route.step == control::Step::kPick) {
    const int i = NearestObject(route.target_cm.head<2>());
    if (i >= 0) {
      const ObjectState o = twin_->Objects()[i];
      row.object_name = o.name;
      row.err_cm = row.ee_cm - Eigen::Vector3d(o.p_B_cm.x(), o.p_B_cm.y(), route.target_cm.z());
    }
  }
  rows_.push_back(row);
}

void TrialJudge::OnGripperDone(const control::Route& route) {
  RouteRow& row = rows_.back();
  if (route.step == control::Step::kPick) {
    // Lifted with the gripper: off the table (centre 1 cm above its resting 0.5 cm) and under the grip point.
    const Eigen::Vector3d grip = twin_->SitePositionCm("grip");
    const auto objects = twin_->Objects();
    held_ = -1;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Eigen::Vector3d& p = objects[i].p_B_cm;
      if (p.z() > 1.5 && (p.head<2>() - grip.head<2>()).norm() < 3.0) held_ = static_cast<int>(i);
    }
    row.success = held_ >= 0;
    if (held_ >= 0) row.object_name = objects[held_].name;
  } else {
    place_rows_.push_back(static_cast<int>(rows_.size()) - 1);
    place_objects_.push_back(held_);
    if (held_ >= 0) row.object_name = twin_->Objects()[held_].name;
    held_ = -1;
  }
}

void TrialJudge::OnSkip(const control::Skip&) { ++skipped_; }

TrialSummary TrialJudge::Finish(const control::SortingOptions& options) {
  TrialSummary s;
  const auto objects = twin_->Objects();
  s.objects = static_cast<int>(objects.size());
  s.skipped = skipped_;
  auto in_its_bin = [&](const ObjectState& o) {
    const auto bin = options.bins_cm.find(o.color);
    return bin != options.bins_cm.end() && std::abs(o.p_B_cm.x() - bin->second.x()) <= bin_half_cm_ &&
           std::abs(o.p_B_cm.y() - bin->second.y()) <= bin_half_cm_ && o.p_B_cm.z() < 3.0;
  };
  // A place succeeded when its object rests in the right bin at the end.
  for (std::size_t k = 0; k < place_rows_.size(); ++k) {
    const int i = place_objects_[k];
    rows_[place_rows_[k]].success = i >= 0 && in_its_bin(objects[i]);
  }
  for (const RouteRow& row : rows_) {
    if (row.route.step == control::Step::kPick && row.success) ++s.picked, ++s.per_color[row.route.color][0];
  }
  for (const ObjectState& o : objects) {
    const bool in = in_its_bin(o);
    if (in) ++s.placed, ++s.per_color[o.color][1];
    s.outcomes.push_back({o.name, o.color, o.p_B_cm, in});
  }
  return s;
}

std::string RoutesCsvHeader() {
  return "trial,object,color,step,target_x_cm,target_y_cm,target_z_cm,ee_x_cm,ee_y_cm,ee_z_cm,err_x_cm,err_y_cm,"
         "err_z_cm,err_xy_cm,err_xyz_cm,cmd_err_xyz_cm,iterations,duration_s,success,body\n";
}

std::string RoutesCsvLine(const RouteRow& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%d,%d,%s,%s,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%.3f,%d,%s\n", r.trial,
                r.route.object, r.route.color.c_str(), std::string(control::ToString(r.route.step)).c_str(), r.route.target_cm.x(), r.route.target_cm.y(),
                r.route.target_cm.z(), r.ee_cm.x(), r.ee_cm.y(), r.ee_cm.z(), r.err_cm.x(), r.err_cm.y(), r.err_cm.z(),
                r.err_cm.head<2>().norm(), r.err_cm.norm(), r.cmd_err_xyz_cm,
                r.route.iterations, r.route.end_s - r.route.start_s, r.success ? 1 : 0, r.object_name.c_str());
  return buf;
}

}  // namespace mearm::sim
