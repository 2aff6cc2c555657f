find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)

# mearm_add_bench(NAME SOURCE DEPS ... SMOKE ARGS ...): a Google Benchmark
# program in bin/, and a CTest smoke run of it (every benchmark executes and
# its checks pass; timings are read from a Release build, never asserted).
function(mearm_add_bench name source)
  cmake_parse_arguments(ARG "" "" "DEPS;SMOKE" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark mearm::core mearm::warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  if(MEARM_BUILD_TESTS)
    add_test(NAME bench_smoke.${name} COMMAND ${name} --benchmark_min_time=0.001 ${ARG_SMOKE})
    set_tests_properties(bench_smoke.${name} PROPERTIES ENVIRONMENT "${MEARM_TEST_ENV}")
  endif()
endfunction()

mearm_add_bench(mearm_kinematics_bench kinematics_bench.cc DEPS mearm::kinematics ${orocos_kdl_LIBRARIES})
target_include_directories(mearm_kinematics_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})

mearm_add_bench(mearm_vision_bench vision_bench.cc DEPS mearm::sim mearm::sim_render mearm::vision)

# The whole trial takes minutes under the sanitizers: the smoke run covers the physics.
mearm_add_bench(mearm_trial_bench trial_bench.cc DEPS mearm::trial
                SMOKE --benchmark_filter=BM_Physics)

# The result writers: journal against the writer before it.
mearm_add_bench(mearm_io_bench io_bench.cc DEPS mearm::io mearm::trial)

# The serial link under hardware-in-the-loop (when the firmware and simavr are there).
if(TARGET mearm_hil AND TARGET firmware)
  mearm_add_bench(mearm_link_bench link_bench.cc DEPS mearm::hil mearm::serial mearm::protocol
                  SMOKE --benchmark_filter=BM_Protocol|BM_Hil_SetJointsRoundTrip)
  add_dependencies(mearm_link_bench firmware)
endif()

# The control panel under Xvfb against the same trial without it (whole processes).
if(TARGET mearm-panel)
  find_package(nlohmann_json 3 REQUIRED)
  mearm_add_bench(mearm_panel_bench panel_bench.cc DEPS nlohmann_json::nlohmann_json)
  target_compile_definitions(mearm_panel_bench PRIVATE MEARM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_dependencies(mearm_panel_bench mearm mearm-panel)
  if(MEARM_BUILD_TESTS)
    set_tests_properties(bench_smoke.mearm_panel_bench PROPERTIES RESOURCE_LOCK xvfb)
    set_property(TEST bench_smoke.mearm_panel_bench APPEND PROPERTY ENVIRONMENT MEARM_BENCH_SMOKE=1)
  endif()
endif()
