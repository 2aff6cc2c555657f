#pragma once
/// @file
/// Closed-form inverse kinematics for the MeArm geometry class
/// (ArmModel::HasClosedForm): base angle from atan2, the constant wrist
/// offset of link 4 subtracted, the cosine rule in the arm plane.

#include <array>
#include <cstddef>

#include <Eigen/Core>

#include "kinematics/arm_model.h"
#include "kinematics/ik_types.h"

namespace mearm::kinematics {

/// Up to four joint solutions, stored inline (no allocation).
class SolutionSet {
 public:
  void push_back(const JointVector& q) { q_[size_++] = q; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const JointVector* begin() const { return q_.data(); }
  const JointVector* end() const { return q_.data() + size_; }
  const JointVector& operator[](std::size_t i) const { return q_[i]; }

 private:
  std::array<JointVector, 4> q_;
  std::size_t size_ = 0;
};

/// Every joint solution (θ1 branch × elbow, up to 4) that places `s` at
/// p_BE_B_cm, limits not applied; angles wrapped into the joint limits where a
/// 2π shift allows. Empty when the target is beyond reach. Requires
/// model.HasClosedForm() (throws std::invalid_argument otherwise).
SolutionSet ClosedFormSolutions(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm);

/// How far (cm) the target lies outside the arm's annulus of reach in the arm
/// plane; ≤ 0 when it is within reach. Requires model.HasClosedForm().
double ReachExcess(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm);

/// Solves by the closed form: the within-limit solution nearest to q_start.
/// The path is {q_start, solution}; iterations = 1.
IkResult SolveAnalytic(const ArmModel& model, const Eigen::Vector3d& p_BE_B_cm,
                       const JointVector& q_start_rad, const IkOptions& options);

}  // namespace mearm::kinematics
