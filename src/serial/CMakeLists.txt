# The serial link to the Uno firmware (termios), and the `serial` backend.
mearm_add_library(serial
  SOURCES serial_port.cc serial_backend.cc
  DEPS mearm::backend mearm::protocol
  PRIVATE_DEPS util)
