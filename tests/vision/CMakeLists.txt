mearm_add_test(vision_test
  SOURCES projection_test.cc detector_test.cc camera_calibration_test.cc truth_match_test.cc
  DEPS mearm::vision opencv_imgproc)
