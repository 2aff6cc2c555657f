mearm_add_test(io_test SOURCES io_test.cc DEPS mearm::io)
