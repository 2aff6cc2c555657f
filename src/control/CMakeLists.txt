mearm_add_library(control
  SOURCES sorting_controller.cc supervisor.cc
  DEPS mearm::backend mearm::kinematics mearm::vision)
