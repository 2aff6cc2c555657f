#include "config/arm_config.h"

#include <optional>

#include "config/archive.h"
#include "kinematics/ik_solver.h"

namespace mearm::config {

namespace {

using Range = std::optional<std::array<double, 2>>;

// arm.yaml as written: cm and degrees, every key optional (a key left out
// keeps the built-in value, bit for bit). Each field is named once, here.
struct DhRowFile {
  std::optional<double> a_cm, alpha_deg, d_cm, theta_offset_deg;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(a_cm));
    a->Visit(MEARM_NVP(alpha_deg));
    a->Visit(MEARM_NVP(d_cm));
    a->Visit(MEARM_NVP(theta_offset_deg));
  }
  void Validate() const {  // a row is the arm's geometry: all of it, or the file is not this arm
    if (!a_cm || !alpha_deg || !d_cm || !theta_offset_deg) {
      throw std::invalid_argument("a DH row needs all of a_cm, alpha_deg, d_cm, theta_offset_deg");
    }
  }
};

struct CouplingFile {
  std::optional<double> theta4_offset_deg;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(theta4_offset_deg));
  }
};

struct JointLimitsFile {
  Range theta1, theta2, theta3;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(theta1));
    a->Visit(MEARM_NVP(theta2));
    a->Visit(MEARM_NVP(theta3));
  }
};

struct BoxFile {
  Range x, y, z;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(x));
    a->Visit(MEARM_NVP(y));
    a->Visit(MEARM_NVP(z));
  }
};

struct IkFile {
  std::optional<kinematics::IkSolverKind> solver;
  std::optional<double> kp, kd, tolerance_cm, sv_cutoff, dls_damping, max_joint_step_deg;
  std::optional<NumberOrInfinity> max_step_cm;
  std::optional<int> max_iterations, stall_iterations;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(solver));
    a->Visit(MEARM_NVP(kp));
    a->Visit(MEARM_NVP(kd));
    a->Visit(MEARM_NVP(tolerance_cm));
    a->Visit(MEARM_NVP(max_iterations));
    a->Visit(MEARM_NVP(sv_cutoff));
    a->Visit(MEARM_NVP(dls_damping));
    a->Visit(MEARM_NVP(max_step_cm));
    a->Visit(MEARM_NVP(max_joint_step_deg));
    a->Visit(MEARM_NVP(stall_iterations));
  }
};

struct ArmFile {
  std::optional<std::vector<DhRowFile>> dh;
  CouplingFile coupling;
  JointLimitsFile joint_limits_deg;
  BoxFile workspace_box_cm;
  std::optional<std::array<double, 3>> initial_pose_deg;
  IkFile ik;
  template <typename A>
  void Serialize(A* a) {
    a->Visit(MEARM_NVP(dh));
    a->Visit(MEARM_NVP(coupling));
    a->Visit(MEARM_NVP(joint_limits_deg));
    a->Visit(MEARM_NVP(workspace_box_cm));
    a->Visit(MEARM_NVP(initial_pose_deg));
    a->Visit(MEARM_NVP(ik));
  }
  void Validate() const {
    if (!dh) throw std::invalid_argument("dh: is required: the arm's 4 DH rows (see models/mearm/arm.yaml)");
    if (dh->size() != 4) throw std::invalid_argument("dh: must be a list of 4 DH rows");
  }
};

constexpr double kRadPerDeg = kinematics::DegToRad(1.0);

template <typename T, typename U>
void Take(const std::optional<T>& from, U* to) {
  if (from) *to = *from;
}

void Take(const std::optional<double>& from, double* to, double scale) {
  if (from) *to = *from * scale;
}

void TakeRange(const Range& from, kinematics::Interval* to, double scale) {
  if (from) *to = {(*from)[0] * scale, (*from)[1] * scale};
}

void ApplyModel(const ArmFile& f, kinematics::ArmModel* m) {
  if (f.dh) {
    for (std::size_t i = 0; i < 4; ++i) {
      const DhRowFile& row = (*f.dh)[i];
      Take(row.a_cm, &m->dh[i].a_cm);
      Take(row.alpha_deg, &m->dh[i].alpha_rad, kRadPerDeg);
      Take(row.d_cm, &m->dh[i].d_cm);
      Take(row.theta_offset_deg, &m->dh[i].theta_offset_rad, kRadPerDeg);
    }
  }
  Take(f.coupling.theta4_offset_deg, &m->theta4_offset_rad, kRadPerDeg);
  TakeRange(f.joint_limits_deg.theta1, &m->joint_limits_rad[0], kRadPerDeg);
  TakeRange(f.joint_limits_deg.theta2, &m->joint_limits_rad[1], kRadPerDeg);
  TakeRange(f.joint_limits_deg.theta3, &m->joint_limits_rad[2], kRadPerDeg);
  TakeRange(f.workspace_box_cm.x, &m->workspace.x_cm, 1.0);
  TakeRange(f.workspace_box_cm.y, &m->workspace.y_cm, 1.0);
  TakeRange(f.workspace_box_cm.z, &m->workspace.z_cm, 1.0);
  if (f.initial_pose_deg) {
    for (int i = 0; i < 3; ++i) m->initial_q_rad[i] = kinematics::DegToRad((*f.initial_pose_deg)[i]);
  }
}

void ApplyIk(const IkFile& f, kinematics::IkOptions* o) {
  Take(f.solver, &o->solver);
  Take(f.kp, &o->kp);
  Take(f.kd, &o->kd);
  Take(f.tolerance_cm, &o->tolerance_cm);
  Take(f.max_iterations, &o->max_iterations);
  Take(f.sv_cutoff, &o->sv_cutoff);
  Take(f.dls_damping, &o->dls_damping);
  if (f.max_step_cm) o->max_step_cm = f.max_step_cm->value;
  Take(f.max_joint_step_deg, &o->max_joint_step_deg);
  Take(f.stall_iterations, &o->stall_iterations);
}

ArmConfig FromRoot(const YamlSource& src, const YAML::Node& root) {
  ArmConfig cfg;
  if (root.IsNull()) {
    throw ConfigError(src.name() + ": is empty: give the arm's dh table (see models/mearm/arm.yaml), or leave "
                      "--config out for the built-in arm");
  }
  const ArmFile file = ReadYaml<ArmFile>(src, root, "");
  ApplyModel(file, &cfg.model);
  ApplyIk(file.ik, &cfg.ik);
  try {
    cfg.model.Validate();
    cfg.ik.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(src.name() + ": " + e.what());
  }
  return cfg;
}

}  // namespace

ArmConfig ParseArmConfig(const std::string& yaml_text, const std::string& source) {
  const YamlSource src(source);
  return FromRoot(src, src.Parse(yaml_text));
}

ArmConfig LoadArmConfig(const std::string& path) {
  const YamlSource src(path);
  return FromRoot(src, src.LoadFile());
}


}  // namespace mearm::config
