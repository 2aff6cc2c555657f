#include "sim/workspace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <random>

#include <mujoco/mujoco.h>

#include "kinematics/target_check.h"
#include "sim/camera.h"
#include "sim/scene.h"

namespace mearm::sim {

namespace {

constexpr double kCmPerM = 100.0;

std::string Cm(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f", v);
  return text;
}

std::vector<WallFootprint> BinWalls(const mjModel* m, const mjData* d) {
  std::vector<WallFootprint> walls;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    if (!body || std::string(body).rfind("bin_", 0) != 0 || m->geom_type[g] != mjGEOM_BOX) continue;
    WallFootprint w;
    w.bin = body;
    w.centre_cm = Eigen::Vector2d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1]) * kCmPerM;
    const mjtNum* x = d->geom_xmat + 9 * g;
    w.R_T_W << x[0], x[1], x[3], x[4];
    w.half_cm = Eigen::Vector2d(m->geom_size[3 * g], m->geom_size[3 * g + 1]) * kCmPerM;
    walls.push_back(w);
  }
  return walls;
}

}  // namespace

std::string LayoutProblem::ToString() const {
  return "objects[" + std::to_string(object) + "] (" + name + ") at (" + Cm(p_cm.x()) + ", " + Cm(p_cm.y()) + ") cm: " + what;
}

std::string NotAdmitted(const std::vector<LayoutProblem>& problems, const std::string& source, const std::string& flag) {
  if (problems.empty()) return "";
  const std::string more = problems.size() > 1 ? " (and " + std::to_string(problems.size() - 1) + " more)" : "";
  return source + ": " + problems.front().ToString() + more + ": move it into the admitted area (README: the workspace), or " +
         flag + " for a test of a failure";
}

double WallFootprint::DistanceCm(const Eigen::Vector2d& p_cm) const {
  const Eigen::Vector2d local = R_T_W.transpose() * (p_cm - centre_cm);
  return (local.cwiseAbs() - half_cm).cwiseMax(0.0).norm();
}

Workspace::Workspace(const Twin& cell, const kinematics::ArmModel& arm, const std::string& camera, const AdmittedArea& a)
    : arm_(arm),
      area_(a),
      camera_(CameraFromModel(cell.model(), cell.data(), camera, a.frame_width_px, a.frame_height_px)),
      walls_(BinWalls(cell.model(), cell.data())) {
  view_min_cm_ = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  view_max_cm_ = -view_min_cm_;
  for (const double u : {-0.5, camera_.width_px - 0.5}) {
    for (const double v : {-0.5, camera_.height_px - 0.5}) {
      Eigen::Vector3d p;
      if (!camera_.PixelToPlane(u, v, 0.0, &p)) continue;
      view_min_cm_ = view_min_cm_.cwiseMin(p.head<2>());
      view_max_cm_ = view_max_cm_.cwiseMax(p.head<2>());
    }
  }
  // A camera whose frame's corners do not all meet the table has no bounded
  // view to draw layouts or a pick map's grid from.
  if (!view_min_cm_.allFinite() || !view_max_cm_.allFinite() || (view_max_cm_ - view_min_cm_).norm() > 1000) {
    throw SimError("camera '" + camera + "': its frame's corners do not all meet the table (it looks above the "
                   "horizon): point it at the table");
  }
}

std::string Workspace::OutOfView(const Eigen::Vector2d& p_cm) const {
  for (int k = 0; k < 16; ++k) {
    const double t = 2.0 * M_PI * k / 16;
    for (const double z : {0.0, area_.object_height_cm}) {
      const Eigen::Vector3d rim(p_cm.x() + area_.object_radius_cm * std::cos(t),
                                p_cm.y() + area_.object_radius_cm * std::sin(t), z);
      Eigen::Vector2d uv;
      const bool in_front = camera_.PointToPixel(rim, &uv);
      if (!in_front || uv.x() < -0.5 || uv.y() < -0.5 || uv.x() >= camera_.width_px - 0.5 ||
          uv.y() >= camera_.height_px - 0.5) {
        return "not wholly inside the camera's " + std::to_string(camera_.width_px) + "x" +
               std::to_string(camera_.height_px) + " view (its rim projects to (" + Cm(uv.x()) + ", " + Cm(uv.y()) +
               ") px)";
      }
    }
  }
  return "";
}

bool Workspace::InView(const Eigen::Vector2d& p_cm) const { return OnTable(p_cm.x(), p_cm.y()) && OutOfView(p_cm).empty(); }

std::string Workspace::InsideABin(const Eigen::Vector2d& p_cm) const {
  std::map<std::string, std::pair<Eigen::Vector2d, Eigen::Vector2d>> bins;  // each bin's walls' box
  for (const WallFootprint& w : walls_) {
    const Eigen::Vector2d reach = (w.R_T_W.cwiseAbs() * w.half_cm);
    auto [it, fresh] = bins.try_emplace(w.bin, w.centre_cm - reach, w.centre_cm + reach);
    if (!fresh) it->second = {it->second.first.cwiseMin(w.centre_cm - reach), it->second.second.cwiseMax(w.centre_cm + reach)};
  }
  for (const auto& [name, box] : bins) {
    if ((p_cm.array() >= box.first.array()).all() && (p_cm.array() <= box.second.array()).all()) return name;
  }
  return "";
}

bool Workspace::OnABin(const Eigen::Vector2d& p_cm) const {
  for (const WallFootprint& w : walls_) {
    if (w.DistanceCm(p_cm) < area_.object_radius_cm) return true;
  }
  return !InsideABin(p_cm).empty();
}

std::optional<Refusal> Workspace::Check(const Eigen::Vector2d& p) const {
  if (!OnTable(p.x(), p.y())) return Refusal{"table", std::string("off the table (") + kTableBounds + ")"};
  if (const std::string why = OutOfView(p); !why.empty()) return Refusal{"view", why};
  double nearest = std::numeric_limits<double>::infinity();
  const WallFootprint* near_wall = nullptr;
  for (const WallFootprint& w : walls_) {
    const double d = w.DistanceCm(p) - area_.object_radius_cm;
    if (d < nearest) nearest = d, near_wall = &w;
  }
  if (near_wall && nearest <= 0) return Refusal{"bin", "it stands on " + near_wall->bin + "'s wall"};
  if (const std::string bin = InsideABin(p); !bin.empty()) return Refusal{"bin", "it stands inside " + bin};
  if (near_wall && nearest < area_.min_gap_cm) {
    return Refusal{"bin", "its edge " + Cm(nearest) + " cm from " + near_wall->bin + "'s wall (the admitted area keeps " +
                              Cm(area_.min_gap_cm) + " cm)"};
  }
  for (const double z : {area_.pick_height_cm, area_.pick_height_cm + area_.approach_cm}) {
    const kinematics::TargetCheck reach = kinematics::CheckTarget(arm_, Eigen::Vector3d(p.x(), p.y(), z));
    if (!reach.ok()) {
      return Refusal{"reach", std::string(z == area_.pick_height_cm ? "its pick target" : "the point above it") +
                                  " is out of reach (" + reach.message + ")"};
    }
  }
  return std::nullopt;
}

std::vector<LayoutProblem> FindLayoutProblems(const Twin& cell, const kinematics::ArmModel& arm, const std::string& camera,
                                              const AdmittedArea& a) {
  const Workspace workspace(cell, arm, camera, a);
  const std::vector<ObjectState> objects = cell.Objects();
  std::vector<LayoutProblem> problems;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Eigen::Vector2d p = objects[i].p_B_cm.head<2>();
    if (const std::optional<Refusal> r = workspace.Check(p)) {
      problems.push_back({static_cast<int>(i), objects[i].name, p, r->rule, r->what});
      continue;
    }
    for (std::size_t k = 0; k < objects.size(); ++k) {
      if (k == i) continue;
      const double edge = (objects[k].p_B_cm.head<2>() - p).norm() - 2 * a.object_radius_cm;
      if (edge < a.min_gap_cm) {
        problems.push_back({static_cast<int>(i), objects[i].name, p, "spacing",
                            "its edge " + Cm(edge) + " cm from objects[" + std::to_string(k) + "] (" + objects[k].name +
                                ") (the paper keeps at least " + Cm(a.min_gap_cm) + " cm)"});
        break;
      }
    }
  }
  return problems;
}

std::string_view ToString(LayoutArea area) { return area == LayoutArea::kPaper ? "paper" : "admitted"; }

std::optional<LayoutArea> ParseLayoutArea(std::string_view name) {
  if (name == "admitted") return LayoutArea::kAdmitted;
  if (name == "paper") return LayoutArea::kPaper;
  return std::nullopt;
}

Layout RandomLayout(std::uint64_t seed, const kinematics::ArmModel& arm, const RandomLayoutOptions& o) {
  const AdmittedArea a;
  const Workspace workspace(*LoadLayoutScene(Layout{}, "random"), arm, "overhead", a);
  Eigen::Vector2d lo = workspace.view_min_cm(), hi = workspace.view_max_cm();
  if (o.area == LayoutArea::kPaper) lo = {-11.0, 32.0}, hi = {17.0, 57.0};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(lo.x(), hi.x()), uy(lo.y(), hi.y());
  Layout layout;
  const double min_dist = 2 * a.object_radius_cm + a.min_gap_cm;
  for (int k = 0; k < o.per_color; ++k) {
    for (const std::string& color : LayoutColors()) {
      bool placed = false;
      for (int attempt = 0; attempt < 10000 && !placed; ++attempt) {
        const double x = ux(rng);  // x before y: one order on every compiler
        const Eigen::Vector2d p(x, uy(rng));
        bool clear = true;
        for (const LayoutObject& other : layout.objects) clear &= std::hypot(p.x() - other.x_cm, p.y() - other.y_cm) >= min_dist;
        if (!clear || workspace.Check(p)) continue;
        layout.objects.push_back({color, p.x(), p.y()});
        placed = true;
      }
      if (!placed) {
        throw SimError("random layout (seed " + std::to_string(seed) + "): no room for another object " +
                       Cm(min_dist) + " cm from the others: lower per_color");
      }
    }
  }
  return layout;
}

}  // namespace mearm::sim
