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

#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinematics/arm_model.h"
#include "sim/twin.h"

namespace mearm::sim {

struct AdmittedArea {
  double object_radius_cm = 1.0;   ///< the cylinders of scenes/table.xml's layouts
  double object_height_cm = 1.0;
  double min_gap_cm = 1.0;         ///< edge to edge, objects and bin walls (paper: at least 1 cm)
  double pick_height_cm = 12.73;   ///< where s stands to grip (paper Table 6)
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

/// The objects of `cell` outside the admitted area (empty: all admitted),
/// in object order, one problem per object (the first rule it breaks).
/// `camera`: the MJCF camera that sees the table. Throws SimError for an
/// unknown camera.
std::vector<LayoutProblem> FindLayoutProblems(const Twin& cell, const kinematics::ArmModel& arm,
                                              const std::string& camera, const AdmittedArea& area = {});

}  // namespace mearm::sim
