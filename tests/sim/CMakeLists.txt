mearm_add_test(sim_test
  SOURCES model_test.cc scene_test.cc
  DEPS mearm::sim mearm::kinematics)
mearm_add_test(render_test
  SOURCES render_test.cc
  DEPS mearm::sim mearm::sim_render mearm::vision mearm::kinematics opencv_imgproc)
