# mearm::mujoco — Debian's libmujoco-dev (2.2.2). Its CMake package names
# /usr/include/libqhull_r/ in the target's include path, a folder no package
# we need installs, so the library is found directly instead.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
if(NOT TARGET mearm_mujoco)
  add_library(mearm_mujoco INTERFACE)
  add_library(mearm::mujoco ALIAS mearm_mujoco)
  target_include_directories(mearm_mujoco SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(mearm_mujoco INTERFACE ${MUJOCO_LIBRARY})
endif()
