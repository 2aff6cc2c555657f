mearm_add_test(control_test
  SOURCES sorting_controller_test.cc
  DEPS mearm::control opencv_imgproc)
