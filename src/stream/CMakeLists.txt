# A trial's events on a byte stream (a pipe to a front end such as
# mearm-panel): one JSON line a message, raw bytes after it when it carries
# them (a camera frame, the twin's compiled model). No GL, no MuJoCo.
find_package(nlohmann_json 3 REQUIRED)
mearm_add_library(stream SOURCES wire.cc DEPS nlohmann_json::nlohmann_json)
