mearm_add_test(config_test SOURCES arm_config_test.cc archive_test.cc yaml_edit_test.cc DEPS mearm::config)
