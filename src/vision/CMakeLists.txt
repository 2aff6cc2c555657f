find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
mearm_add_library(vision
  SOURCES color_profile.cc detector.cc projection.cc camera_calibration.cc truth_match.cc color.cc
  DEPS Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d)
