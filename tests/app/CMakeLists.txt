find_package(nlohmann_json 3 REQUIRED)
mearm_add_test(cli_test SOURCES cli_test.cc DEPS nlohmann_json::nlohmann_json)
add_dependencies(cli_test mearm)
