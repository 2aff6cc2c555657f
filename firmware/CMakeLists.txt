# The Uno firmware, cross-compiled with Debian's gcc-avr and avr-libc as part
# of the project's build (skipped, with a message, when avr-gcc is missing).
find_program(AVR_GCC avr-gcc)
find_program(AVR_OBJCOPY avr-objcopy)
find_program(AVR_SIZE avr-size)
if(NOT AVR_GCC OR NOT AVR_OBJCOPY OR NOT AVR_SIZE)
  message(STATUS "firmware: avr-gcc, avr-objcopy or avr-size not found (apt-get install gcc-avr avr-libc): not built")
  return()
endif()

set(MEARM_FW_FLAGS -mmcu=atmega328p -DF_CPU=16000000UL -Os -std=c99 -Wall -Wextra -Werror
    -ffunction-sections -fdata-sections -Wl,--gc-sections -I${PROJECT_SOURCE_DIR}/src)
set(MEARM_FW_DEPS ${CMAKE_CURRENT_SOURCE_DIR}/mearm_fw.c ${PROJECT_SOURCE_DIR}/src/protocol/protocol.h)

# mearm_fw.elf / .hex: what goes on the Uno. mearm_fw_test.elf: the same with
# the test hook (a message that stalls the loop, for the watchdog test).
add_custom_command(OUTPUT mearm_fw.elf
  COMMAND ${AVR_GCC} ${MEARM_FW_FLAGS} ${CMAKE_CURRENT_SOURCE_DIR}/mearm_fw.c -o mearm_fw.elf
  DEPENDS ${MEARM_FW_DEPS} VERBATIM)
add_custom_command(OUTPUT mearm_fw.hex
  COMMAND ${AVR_OBJCOPY} -O ihex -R .eeprom mearm_fw.elf mearm_fw.hex
  DEPENDS mearm_fw.elf VERBATIM)
add_custom_command(OUTPUT mearm_fw_test.elf
  COMMAND ${AVR_GCC} ${MEARM_FW_FLAGS} -DMEARM_TEST_HOOKS ${CMAKE_CURRENT_SOURCE_DIR}/mearm_fw.c -o mearm_fw_test.elf
  DEPENDS ${MEARM_FW_DEPS} VERBATIM)
add_custom_target(firmware ALL DEPENDS mearm_fw.elf mearm_fw.hex mearm_fw_test.elf)
set(MEARM_FIRMWARE_ELF ${CMAKE_CURRENT_BINARY_DIR}/mearm_fw.elf CACHE INTERNAL "")
set(MEARM_FIRMWARE_TEST_ELF ${CMAKE_CURRENT_BINARY_DIR}/mearm_fw_test.elf CACHE INTERNAL "")
