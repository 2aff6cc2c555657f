# Configuration files: one generic YAML archive that knows no module (each
# struct names its fields in Serialize), the arm (kinematics) and the vision
# files (detection profiles, camera calibrations). No MuJoCo, no serial code:
# the trial library reads the sim's and the board's files with the same archive.
find_package(yaml-cpp REQUIRED)
mearm_add_library(config
  SOURCES archive.cc paths.cc arm_config.cc vision_config.cc yaml_edit.cc
  DEPS mearm::io mearm::kinematics mearm::vision mearm::control yaml-cpp)
target_compile_definitions(mearm_config PRIVATE MEARM_DATA_DIR="${MEARM_DATA_DIR}")
