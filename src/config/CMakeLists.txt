find_package(yaml-cpp REQUIRED)
mearm_add_library(config
  SOURCES archive.cc yaml_reader.cc arm_config.cc vision_config.cc servo_config.cc error_config.cc servo_calibration.cc
  DEPS mearm::kinematics mearm::vision mearm::sim mearm::serial yaml-cpp)
target_compile_definitions(mearm_config PRIVATE MEARM_DATA_DIR="${MEARM_DATA_DIR}")
