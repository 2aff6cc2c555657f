# One library per capability; dependencies point one way:
#   backend (interfaces only)
#   kinematics (Eigen)   vision (OpenCV)
#        \                 /
#         sim (MuJoCo) ----      sim_render (GL: OSMesa | EGL)
#              \                  /
#   config (yaml-cpp) <- app (CLI11, nlohmann-json)
#   stats (the standard library only; sim draws its error model from its seeding)
#   protocol (one C99 header, shared with firmware/)   hil (simavr: the firmware ELF)
add_subdirectory(backend)
add_subdirectory(protocol)
add_subdirectory(stats)
add_subdirectory(kinematics)
add_subdirectory(vision)
add_subdirectory(sim)
add_subdirectory(control)
add_subdirectory(config)
add_subdirectory(hil)
add_subdirectory(app)
