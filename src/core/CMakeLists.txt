# Header-only basics every library may use: units and name-value pairs.
add_library(mearm_core INTERFACE)
add_library(mearm::core ALIAS mearm_core)
target_include_directories(mearm_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
