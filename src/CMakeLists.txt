# One library per capability; dependencies point one way:
#   kinematics (Eigen)  <-  config (yaml-cpp)  <-  app (CLI11, nlohmann-json)
add_subdirectory(kinematics)
add_subdirectory(config)
add_subdirectory(app)
