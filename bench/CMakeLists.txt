find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)

add_executable(mearm_kinematics_bench kinematics_bench.cc)
target_include_directories(mearm_kinematics_bench PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(mearm_kinematics_bench PRIVATE mearm::kinematics benchmark::benchmark
                      ${orocos_kdl_LIBRARIES} mearm::warnings)
set_target_properties(mearm_kinematics_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# Smoke run in CTest: every benchmark executes (and every solve succeeds);
# the timings themselves are read from a Release build, never asserted.
if(MEARM_BUILD_TESTS)
  add_test(NAME bench_smoke.kinematics
           COMMAND mearm_kinematics_bench --benchmark_min_time=0.001)
  set_tests_properties(bench_smoke.kinematics PROPERTIES ENVIRONMENT "${MEARM_TEST_ENV}")
endif()

add_executable(mearm_vision_bench vision_bench.cc)
target_link_libraries(mearm_vision_bench PRIVATE mearm::sim mearm::sim_render mearm::vision benchmark::benchmark
                      mearm::warnings)
set_target_properties(mearm_vision_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(MEARM_BUILD_TESTS)
  add_test(NAME bench_smoke.vision COMMAND mearm_vision_bench --benchmark_min_time=0.001)
  set_tests_properties(bench_smoke.vision PROPERTIES ENVIRONMENT "${MEARM_TEST_ENV}")
endif()

add_executable(mearm_trial_bench trial_bench.cc)
target_link_libraries(mearm_trial_bench PRIVATE mearm::sim_trial mearm::sim_render mearm::control benchmark::benchmark
                      mearm::warnings)
set_target_properties(mearm_trial_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
if(MEARM_BUILD_TESTS)
  # The whole trial is minutes under the sanitizers: the smoke run covers the physics.
  add_test(NAME bench_smoke.trial COMMAND mearm_trial_bench --benchmark_filter=BM_Physics --benchmark_min_time=0.001)
  set_tests_properties(bench_smoke.trial PROPERTIES ENVIRONMENT "${MEARM_TEST_ENV}")
endif()
