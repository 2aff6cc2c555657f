#pragma once
/// @file
/// The admitted area: where an object must stand for the arm to sort it.
/// One rule, in numbers, checked on a loaded cell for every command that
/// takes a layout or a scene (render, sort, the viewer, calibrate-camera;
/// random layouts draw inside it):
///
///  - on the table;
///  - wholly inside the camera's view (its rim, bottom and top, projects
///    inside the frame);
///  - its edge at least `min_gap_cm` (the paper's 1 cm) from every bin wall
///    and from every other object;
///  - its pick target (its centre at the pick height) reachable by the arm.
///
///     for (const sim::LayoutProblem& p : sim::FindLayoutProblems(*twin, arm, "overhead")) ...

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinematics/arm_model.h"
#include "sim/scene.h"
#include "sim/twin.h"
#include "vision/projection.h"

namespace mearm::sim {

struct AdmittedArea {
  double object_radius_cm = 1.0;   ///< the cylinders of scenes/table.xml's layouts
  double object_height_cm = 1.0;
  double min_gap_cm = 1.0;         ///< edge to edge, objects and bin walls (paper: at least 1 cm)
  double pick_height_cm = 12.73;   ///< where s stands to grip (paper Table 6)
  /// The gripper arm swings this high above the pick (control::SortingOptions):
  /// that point must be reachable too.
  double approach_cm = 5.0;
  int frame_width_px = 640, frame_height_px = 480;  ///< the camera's frame
};

/// One object outside the admitted area, and the rule it breaks.
struct LayoutProblem {
  int object = 0;          ///< index into Twin::Objects()
  std::string name;        ///< its body's name
  Eigen::Vector2d p_cm;    ///< its centre on the table
  std::string rule;        ///< "table", "view", "bin", "spacing" or "reach"
  std::string what;        ///< the rule broken, with its numbers
  /// "objects[3] (obj03_red) at (-13.00, 45.00) cm: its edge 0.20 cm from bin_red's wall (the admitted area keeps 1 cm)"
  std::string ToString() const;
};

/// The one line that refuses a cell: "SOURCE: <the first problem> (and N
/// more): move it into the admitted area (README: the workspace), or FLAG
/// for a test of a failure". `flag`: how the caller lets it run anyway
/// ("--allow-unsortable", or a trial file's "allow_unsortable").
std::string NotAdmitted(const std::vector<LayoutProblem>& problems, const std::string& source, const std::string& flag);

/// A rule one object breaks on its own (every rule but spacing).
struct Refusal {
  std::string rule;  ///< "table", "view", "bin" or "reach"
  std::string what;
};

/// A bin wall's footprint on the table: a box turned about z, in cm.
struct WallFootprint {
  std::string bin;               ///< its body's name ("bin_red")
  Eigen::Vector2d centre_cm;
  Eigen::Matrix2d R_T_W;         ///< wall frame → table
  Eigen::Vector2d half_cm;
  /// Distance from a point to the footprint (0 inside).
  double DistanceCm(const Eigen::Vector2d& p_cm) const;
};

/// The admitted area of one cell: its camera, its bins' walls and the arm,
/// read once from a loaded twin (its objects are ignored).
class Workspace {
 public:
  /// `camera`: the MJCF camera that sees the table. Throws SimError for an
  /// unknown camera.
  Workspace(const Twin& cell, const kinematics::ArmModel& arm, const std::string& camera, const AdmittedArea& area = {});

  /// The first rule a lone object centred at p breaks; nullopt: admitted.
  std::optional<Refusal> Check(const Eigen::Vector2d& p_cm) const;
  /// The object wholly inside the camera's frame (and on the table).
  bool InView(const Eigen::Vector2d& p_cm) const;
  /// The object would stand on a bin's wall or inside a bin.
  bool OnABin(const Eigen::Vector2d& p_cm) const;
  /// The table's points the frame's corners project to (the object's
  /// bottom): the box every object in view lies in, cm.
  Eigen::Vector2d view_min_cm() const { return view_min_cm_; }
  Eigen::Vector2d view_max_cm() const { return view_max_cm_; }
  const std::vector<WallFootprint>& walls() const { return walls_; }
  const vision::PinholeCamera& camera() const { return camera_; }
  const AdmittedArea& area() const { return area_; }

 private:
  std::string OutOfView(const Eigen::Vector2d& p_cm) const;
  /// The bin whose walls surround p ("": none).
  std::string InsideABin(const Eigen::Vector2d& p_cm) const;
  kinematics::ArmModel arm_;  // a copy: a temporary may be passed
  AdmittedArea area_;
  vision::PinholeCamera camera_;
  std::vector<WallFootprint> walls_;
  Eigen::Vector2d view_min_cm_, view_max_cm_;
};

/// The objects of `cell` outside the admitted area (empty: all admitted),
/// in object order, one problem per object (the first rule it breaks).
/// `camera`: the MJCF camera that sees the table. Throws SimError for an
/// unknown camera.
std::vector<LayoutProblem> FindLayoutProblems(const Twin& cell, const kinematics::ArmModel& arm,
                                              const std::string& camera, const AdmittedArea& area = {});

/// Where random layouts draw from.
enum class LayoutArea {
  kAdmitted,  ///< the whole admitted area of the cell (the default)
  kPaper,     ///< the box [−11, 17] × [32, 57] cm from the paper's leftmost object, within the admitted area
};
std::string_view ToString(LayoutArea area);
/// Parses "admitted" or "paper".
std::optional<LayoutArea> ParseLayoutArea(std::string_view name);

struct RandomLayoutOptions {
  int per_color = 4;
  LayoutArea area = LayoutArea::kAdmitted;
};

/// A layout from its own seeded stream: per_color objects of each colour
/// drawn uniformly over the area, every one admitted (sim/workspace.h: in
/// the default cell's view, 1 cm from the bins and from each other,
/// reachable). Throws SimError when the area cannot hold them.
Layout RandomLayout(std::uint64_t seed, const kinematics::ArmModel& arm, const RandomLayoutOptions& options = {});

}  // namespace mearm::sim
