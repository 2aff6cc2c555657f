mearm_add_test(stats_test
  SOURCES stats_test.cc bootstrap_test.cc
  DEPS mearm::stats)
