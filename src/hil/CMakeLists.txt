# The firmware in simavr (hardware-in-the-loop without hardware).
find_library(SIMAVR_LIB simavr)
find_path(SIMAVR_INCLUDE simavr/sim_avr.h)
if(NOT SIMAVR_LIB OR NOT SIMAVR_INCLUDE)
  message(STATUS "hil: libsimavr not found (apt-get install libsimavr-dev simavr): not built")
  return()
endif()
mearm_add_library(hil SOURCES elf_check.cc avr_sim.cc hil_backend.cc virtual_board.cc DEPS mearm::serial mearm::sim)
# simavr's headers include each other as "sim_irq.h": its folder on the path.
target_include_directories(mearm_hil PRIVATE ${SIMAVR_INCLUDE}/simavr)
target_link_libraries(mearm_hil PRIVATE ${SIMAVR_LIB} pthread)
target_compile_definitions(mearm_hil PRIVATE MEARM_FIRMWARE_ELF_DEFAULT="${PROJECT_BINARY_DIR}/firmware/mearm_fw.elf")
