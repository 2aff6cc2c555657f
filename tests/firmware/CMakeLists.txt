# The firmware's size, against the issue's budget: flash <= 16 KB, RAM <= 1 KB
# (avr-size prints the figures in the test log).
if(TARGET firmware)
  add_test(NAME firmware.size
    COMMAND sh ${PROJECT_SOURCE_DIR}/tools/check_avr_size.sh ${AVR_SIZE} ${MEARM_FIRMWARE_ELF} 16384 1024)
endif()

# The firmware ELF in simavr, asserted in simulated time.
if(TARGET firmware AND TARGET mearm_hil)
  mearm_add_test(firmware_test SOURCES firmware_test.cc DEPS mearm::hil mearm::protocol)
  add_dependencies(firmware_test firmware)
  target_compile_definitions(firmware_test PRIVATE MEARM_FIRMWARE_TEST_ELF="${MEARM_FIRMWARE_TEST_ELF}")
  mearm_add_test(hil_test SOURCES hil_test.cc DEPS mearm::hil mearm::serial)
  add_dependencies(hil_test firmware)
  target_compile_definitions(hil_test PRIVATE MEARM_FIRMWARE_ELF="${MEARM_FIRMWARE_ELF}")
  mearm_add_test(elf_check_test SOURCES elf_check_test.cc DEPS mearm::hil)
  add_dependencies(elf_check_test firmware)
  target_compile_definitions(elf_check_test PRIVATE MEARM_FIRMWARE_ELF="${MEARM_FIRMWARE_ELF}")
endif()
