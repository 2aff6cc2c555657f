mearm_add_test(cli_test SOURCES cli_test.cc DEPS mearm::kinematics)
add_dependencies(cli_test mearm)
