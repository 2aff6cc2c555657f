mearm_add_test(config_test SOURCES arm_config_test.cc error_config_test.cc servo_calibration_test.cc DEPS mearm::config)
