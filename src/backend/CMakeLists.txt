# Interfaces only: what the controller needs from an arm and a camera.
find_package(OpenCV REQUIRED COMPONENTS core)
add_library(mearm_backend INTERFACE)
add_library(mearm::backend ALIAS mearm_backend)
target_include_directories(mearm_backend INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mearm_backend INTERFACE opencv_core)
