find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

# The CLI's commands as a library, so tests can drive them in-process too.
mearm_add_library(cli
  SOURCES
    cli_common.cc
    cmd_kinematics.cc
    cmd_vision.cc
    cmd_sort.cc
    cmd_calibrate.cc
    cmd_board.cc
    cmd_calibrate_camera.cc
    cmd_montecarlo.cc
    cmd_pickmap.cc
    progress.cc
  DEPS mearm::io mearm::trial mearm::kinematics mearm::config mearm::capture mearm::serial mearm::vision mearm::sim mearm::sim_render mearm::control mearm::stats
       CLI11::CLI11
       nlohmann_json::nlohmann_json opencv_imgcodecs opencv_videoio)

# `--backend hil`: when the firmware and simavr are there.
if(TARGET mearm_hil AND TARGET firmware)
  target_link_libraries(mearm_cli PUBLIC mearm::hil)
  target_compile_definitions(mearm_cli PRIVATE MEARM_HAVE_HIL)
  add_dependencies(mearm_cli firmware)
endif()

add_executable(mearm main.cc)
target_link_libraries(mearm PRIVATE mearm::cli mearm::warnings)
set_target_properties(mearm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# The window viewer: GLFW + the system's OpenGL, no OSMesa (see view_main.cc).
find_package(glfw3 3.3 QUIET)
find_package(OpenGL QUIET)
if(glfw3_FOUND AND OpenGL_FOUND)
  add_executable(mearm-view view_main.cc)
  target_link_libraries(mearm-view PRIVATE mearm::sim CLI11::CLI11 glfw OpenGL::GL opencv_imgcodecs opencv_imgproc
                        mearm::warnings)
  set_target_properties(mearm-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
