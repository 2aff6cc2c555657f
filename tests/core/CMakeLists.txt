mearm_add_test(core_test SOURCES json_test.cc DEPS mearm::core)
