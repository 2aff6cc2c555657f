#include "config/arm_config.h"

#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "config/yaml_reader.h"

#include "kinematics/ik_solver.h"

namespace mearm::config {

namespace {

using kinematics::DegToRad;
using kinematics::Interval;

using Reader = YamlReader;

void ReadModel(const Reader& r, const YAML::Node& root, kinematics::ArmModel* m) {
  if (const YAML::Node dh = root["dh"]) {
    if (!dh.IsSequence() || dh.size() != 4) r.Fail(dh, "dh", "must be a list of 4 DH rows");
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string f = "dh[" + std::to_string(i) + "].";
      r.RequireMap(dh[i], "dh[" + std::to_string(i) + "]",
                   {"a_cm", "alpha_deg", "d_cm", "theta_offset_deg"});
      r.MaybeNumber(dh[i], "a_cm", f, &m->dh[i].a_cm);
      r.MaybeNumber(dh[i], "alpha_deg", f, &m->dh[i].alpha_rad, DegToRad(1.0));
      r.MaybeNumber(dh[i], "d_cm", f, &m->dh[i].d_cm);
      r.MaybeNumber(dh[i], "theta_offset_deg", f, &m->dh[i].theta_offset_rad, DegToRad(1.0));
    }
  }
  if (const YAML::Node c = root["coupling"]) {
    r.RequireMap(c, "coupling", {"theta4_offset_deg"});
    r.MaybeNumber(c, "theta4_offset_deg", "coupling.", &m->theta4_offset_rad, DegToRad(1.0));
  }
  if (const YAML::Node lim = root["joint_limits_deg"]) {
    r.RequireMap(lim, "joint_limits_deg", {"theta1", "theta2", "theta3"});
    for (int i = 0; i < 3; ++i) {
      const std::string key = "theta" + std::to_string(i + 1);
      if (lim[key]) m->joint_limits_rad[i] = r.Range(lim[key], "joint_limits_deg." + key, DegToRad(1.0));
    }
  }
  if (const YAML::Node box = root["workspace_box_cm"]) {
    r.RequireMap(box, "workspace_box_cm", {"x", "y", "z"});
    if (box["x"]) m->workspace.x_cm = r.Range(box["x"], "workspace_box_cm.x", 1.0);
    if (box["y"]) m->workspace.y_cm = r.Range(box["y"], "workspace_box_cm.y", 1.0);
    if (box["z"]) m->workspace.z_cm = r.Range(box["z"], "workspace_box_cm.z", 1.0);
  }
  if (const YAML::Node q = root["initial_pose_deg"]) {
    if (!q.IsSequence() || q.size() != 3) r.Fail(q, "initial_pose_deg", "must be [theta1, theta2, theta3]");
    for (std::size_t i = 0; i < 3; ++i) {
      m->initial_q_rad[i] = DegToRad(r.Number(q[i], "initial_pose_deg[" + std::to_string(i) + "]"));
    }
  }
}

void ReadIk(const Reader& r, const YAML::Node& ik, kinematics::IkOptions* o) {
  r.RequireMap(ik, "ik",
               {"solver", "kp", "kd", "tolerance_cm", "max_iterations", "sv_cutoff", "dls_damping",
                "max_step_cm", "max_joint_step_deg", "stall_iterations"});
  if (ik["solver"]) {
    const std::string name = ik["solver"].as<std::string>();
    const auto kind = kinematics::ParseSolverKind(name);
    if (!kind) r.Fail(ik["solver"], "ik.solver", "unknown solver '" + name + "' (pdpij, dls, analytic)");
    o->solver = *kind;
  }
  r.MaybeNumber(ik, "kp", "ik.", &o->kp);
  r.MaybeNumber(ik, "kd", "ik.", &o->kd);
  r.MaybeNumber(ik, "tolerance_cm", "ik.", &o->tolerance_cm);
  r.MaybeNumber(ik, "sv_cutoff", "ik.", &o->sv_cutoff);
  r.MaybeNumber(ik, "dls_damping", "ik.", &o->dls_damping);
  r.MaybeNumber(ik, "max_step_cm", "ik.", &o->max_step_cm);
  r.MaybeNumber(ik, "max_joint_step_deg", "ik.", &o->max_joint_step_deg);
  if (ik["max_iterations"]) o->max_iterations = r.Integer(ik["max_iterations"], "ik.max_iterations");
  if (ik["stall_iterations"]) o->stall_iterations = r.Integer(ik["stall_iterations"], "ik.stall_iterations");
}

}  // namespace

ArmConfig ParseArmConfig(const std::string& yaml_text, const std::string& source) {
  const Reader r(source);
  const YAML::Node root = r.Parse(yaml_text);
  ArmConfig cfg;
  if (root.IsNull()) return cfg;
  r.RequireMap(root, "",
               {"dh", "coupling", "joint_limits_deg", "workspace_box_cm", "initial_pose_deg", "ik"});
  ReadModel(r, root, &cfg.model);
  if (root["ik"]) ReadIk(r, root["ik"], &cfg.ik);
  try {
    cfg.model.Validate();
    cfg.ik.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return cfg;
}

ArmConfig LoadArmConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the arm configuration (check the path)");
  std::stringstream text;
  text << in.rdbuf();
  return ParseArmConfig(text.str(), path);
}

std::string ShippedArmConfigPath() { return std::string(MEARM_DATA_DIR) + "/models/mearm/arm.yaml"; }

}  // namespace mearm::config
