find_package(OpenCV REQUIRED COMPONENTS core videoio)
mearm_add_test(trial_test
  SOURCES trial_config_test.cc run_trial_test.cc archive_test.cc
  DEPS mearm::trial opencv_videoio)
