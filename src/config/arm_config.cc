#include "config/arm_config.h"

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "kinematics/ik_solver.h"

namespace mearm::config {

namespace {

using kinematics::DegToRad;
using kinematics::Interval;

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& field,
                         const std::string& what) const {
    std::ostringstream s;
    s << source_;
    if (node.IsDefined() && node.Mark().line >= 0) s << ":" << node.Mark().line + 1;
    s << ": " << field << ": " << what;
    throw ConfigError(s.str());
  }

  void RequireMap(const YAML::Node& node, const std::string& field,
                  const std::set<std::string>& known) const {
    if (!node.IsMap()) Fail(node, field, "must be a mapping");
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (!known.count(key)) {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        Fail(kv.first, field.empty() ? key : field + "." + key,
             "unknown key (expected one of: " + list + ")");
      }
    }
  }

  double Number(const YAML::Node& node, const std::string& field) const {
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      Fail(node, field, "must be a number, got '" + Scalar(node) + "'");
    }
  }

  int Integer(const YAML::Node& node, const std::string& field) const {
    try {
      return node.as<int>();
    } catch (const YAML::Exception&) {
      Fail(node, field, "must be an integer, got '" + Scalar(node) + "'");
    }
  }

  void MaybeNumber(const YAML::Node& parent, const char* key, const std::string& prefix,
                   double* out, double scale = 1.0) const {
    if (parent[key]) *out = Number(parent[key], prefix + key) * scale;
  }

  Interval Range(const YAML::Node& node, const std::string& field, double scale) const {
    if (!node.IsSequence() || node.size() != 2) Fail(node, field, "must be [min, max]");
    return {Number(node[0], field + "[0]") * scale, Number(node[1], field + "[1]") * scale};
  }

 private:
  static std::string Scalar(const YAML::Node& node) {
    return node.IsScalar() ? node.Scalar() : std::string("<not a scalar>");
  }
  std::string source_;
};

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
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(source + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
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
