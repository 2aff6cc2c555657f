# The serial protocol shared with the firmware: one C99 header, no library.
add_library(mearm_protocol INTERFACE)
add_library(mearm::protocol ALIAS mearm_protocol)
target_include_directories(mearm_protocol INTERFACE ${PROJECT_SOURCE_DIR}/src)
