#include "sim/workspace.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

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

// A bin wall's footprint: a box turned about z, in cm.
struct Wall {
  std::string bin;
  Eigen::Vector2d centre_cm;
  Eigen::Matrix2d R;  // wall frame → table, the xy block of the geom's rotation
  Eigen::Vector2d half_cm;
};

std::vector<Wall> BinWalls(const mjModel* m, const mjData* d) {
  std::vector<Wall> walls;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    if (!body || std::string(body).rfind("bin_", 0) != 0 || m->geom_type[g] != mjGEOM_BOX) continue;
    Wall w;
    w.bin = body;
    w.centre_cm = Eigen::Vector2d(d->geom_xpos[3 * g], d->geom_xpos[3 * g + 1]) * kCmPerM;
    const mjtNum* x = d->geom_xmat + 9 * g;
    w.R << x[0], x[1], x[3], x[4];
    w.half_cm = Eigen::Vector2d(m->geom_size[3 * g], m->geom_size[3 * g + 1]) * kCmPerM;
    walls.push_back(w);
  }
  return walls;
}

// Distance from a point to a wall's footprint, cm (0 inside).
double DistanceCm(const Wall& w, const Eigen::Vector2d& p_cm) {
  const Eigen::Vector2d local = w.R.transpose() * (p_cm - w.centre_cm);
  const Eigen::Vector2d outside = (local.cwiseAbs() - w.half_cm).cwiseMax(0.0);
  return outside.norm();
}

// Why the object is not wholly in the camera's frame; empty when it is.
std::string OutOfView(const vision::PinholeCamera& cam, const Eigen::Vector2d& p_cm, const AdmittedArea& a) {
  for (int k = 0; k < 16; ++k) {
    const double t = 2.0 * M_PI * k / 16;
    for (const double z : {0.0, a.object_height_cm}) {
      const Eigen::Vector3d rim(p_cm.x() + a.object_radius_cm * std::cos(t), p_cm.y() + a.object_radius_cm * std::sin(t), z);
      Eigen::Vector2d uv;
      const bool in_front = cam.PointToPixel(rim, &uv);
      if (!in_front || uv.x() < -0.5 || uv.y() < -0.5 || uv.x() >= cam.width_px - 0.5 || uv.y() >= cam.height_px - 0.5) {
        return "not wholly inside the camera's " + std::to_string(cam.width_px) + "x" + std::to_string(cam.height_px) +
               " view (its rim projects to (" + Cm(uv.x()) + ", " + Cm(uv.y()) + ") px)";
      }
    }
  }
  return "";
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

std::vector<LayoutProblem> FindLayoutProblems(const Twin& cell, const kinematics::ArmModel& arm, const std::string& camera,
                                              const AdmittedArea& a) {
  const vision::PinholeCamera cam = CameraFromModel(cell.model(), cell.data(), camera, a.frame_width_px, a.frame_height_px);
  const std::vector<Wall> walls = BinWalls(cell.model(), cell.data());
  const std::vector<ObjectState> objects = cell.Objects();
  const std::string gap = Cm(a.min_gap_cm) + " cm";
  std::vector<LayoutProblem> problems;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Eigen::Vector2d p = objects[i].p_B_cm.head<2>();
    auto fail = [&](const std::string& rule, const std::string& what) {
      problems.push_back({static_cast<int>(i), objects[i].name, p, rule, what});
    };
    if (!OnTable(p.x(), p.y())) {
      fail("table", std::string("off the table (") + kTableBounds + ")");
      continue;
    }
    if (const std::string why = OutOfView(cam, p, a); !why.empty()) {
      fail("view", why);
      continue;
    }
    double nearest = std::numeric_limits<double>::infinity();
    const Wall* near_wall = nullptr;
    for (const Wall& w : walls) {
      const double d = DistanceCm(w, p) - a.object_radius_cm;
      if (d < nearest) nearest = d, near_wall = &w;
    }
    if (near_wall && nearest < a.min_gap_cm) {
      fail("bin", nearest <= 0 ? "it stands on " + near_wall->bin + "'s wall"
                               : "its edge " + Cm(nearest) + " cm from " + near_wall->bin +
                                     "'s wall (the admitted area keeps " + gap + ")");
      continue;
    }
    bool spaced = true;
    for (std::size_t k = 0; k < objects.size() && spaced; ++k) {
      if (k == i) continue;
      const double edge = (objects[k].p_B_cm.head<2>() - p).norm() - 2 * a.object_radius_cm;
      if (edge < a.min_gap_cm) {
        fail("spacing", "its edge " + Cm(edge) + " cm from objects[" + std::to_string(k) + "] (" + objects[k].name +
                            ") (the paper keeps at least " + gap + ")");
        spaced = false;
      }
    }
    if (!spaced) continue;
    const kinematics::TargetCheck reach = kinematics::CheckTarget(arm, Eigen::Vector3d(p.x(), p.y(), a.pick_height_cm));
    if (!reach.ok()) fail("reach", "its pick target is out of reach (" + reach.message + ")");
  }
  return problems;
}

}  // namespace mearm::sim
