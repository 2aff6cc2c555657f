mearm_add_test(protocol_test SOURCES protocol_test.cc DEPS mearm::protocol)

# libFuzzer on the frame decoder (clang only): -DMEARM_FUZZ=ON with clang;
# CTest runs it for a bounded time.
if(MEARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MEARM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_executable(protocol_fuzz frame_decode_fuzz.cc)
  target_link_libraries(protocol_fuzz PRIVATE mearm::protocol mearm::warnings)
  target_compile_options(protocol_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(protocol_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  set(MEARM_FUZZ_SECONDS 30 CACHE STRING "How long CTest runs each fuzz target")
  add_test(NAME protocol_fuzz.frame_decode
           COMMAND sh -c "rm -rf corpus && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/corpus' corpus && chmod -R u+w corpus && ./protocol_fuzz -max_total_time=${MEARM_FUZZ_SECONDS} -seed=1 -print_final_stats=1 corpus"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(protocol_fuzz.frame_decode PROPERTIES TIMEOUT 300)
endif()
