find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# The CLI's commands as a library, so tests can drive them in-process too.
mearm_add_library(cli
  SOURCES
    cli_common.cc
    cmd_kinematics.cc
  DEPS mearm::kinematics mearm::config CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(mearm main.cc)
target_link_libraries(mearm PRIVATE mearm::cli mearm::warnings)
set_target_properties(mearm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
