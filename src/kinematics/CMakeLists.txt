mearm_add_library(kinematics
  SOURCES
    arm_model.cc
    forward_kinematics.cc
    pseudo_inverse.cc
    target_check.cc
    analytic_ik.cc
    iterative_ik.cc
    ik_solver.cc
  DEPS Eigen3::Eigen)
