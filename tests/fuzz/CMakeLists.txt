# libFuzzer targets for every parser a user's file meets (clang only,
# -DMEARM_FUZZ=ON): the layout JSON, each YAML loader, the campaign CSV
# reader (and the serial frame decoder, tests/protocol). CTest runs each for
# MEARM_FUZZ_SECONDS from its seed corpus, with a fixed seed; a crash, a
# leak, undefined behaviour or an exception other than the parser's own
# errors fails it.
function(mearm_add_fuzz name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE ${ARG_DEPS} mearm::warnings)
  target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME fuzz.${name}
           COMMAND sh -c "rm -rf corpus_${name} && cp -r '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}' corpus_${name} && chmod -R u+w corpus_${name} && ./${name}_fuzz -max_total_time=${MEARM_FUZZ_SECONDS} -seed=1 -max_len=65536 -rss_limit_mb=4096 -print_final_stats=1 corpus_${name}"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(fuzz.${name} PROPERTIES TIMEOUT 600)
endfunction()

mearm_add_fuzz(layout DEPS mearm::sim)
mearm_add_fuzz(yaml DEPS mearm::config mearm::trial)
mearm_add_fuzz(campaign_csv DEPS mearm::trial)
