find_package(GTest REQUIRED)

include(GoogleTest)

# mearm_add_test(NAME SOURCES... DEPS ...): one GoogleTest binary, its cases
# registered with CTest one by one. A case that calls GTEST_SKIP is reported
# by CTest as skipped, not passed (tools/setup.sh test fails on any skip).
function(mearm_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main mearm::warnings)
  target_compile_definitions(${name} PRIVATE MEARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MEARM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "${MEARM_TEST_ENV}" SKIP_REGULAR_EXPRESSION "SKIPPED ]" TIMEOUT 900
                                  ${ARG_PROPERTIES})
endfunction()

add_subdirectory(kinematics)
add_subdirectory(config)
add_subdirectory(app)
add_subdirectory(sim)
add_subdirectory(vision)
add_subdirectory(control)
add_subdirectory(stats)
add_subdirectory(protocol)
add_subdirectory(firmware)
add_subdirectory(capture)
add_subdirectory(trial)
add_subdirectory(io)
if(MEARM_FUZZ)
  add_subdirectory(fuzz)
endif()

# The layering in the sources (the link-level check runs when CMake configures).
add_test(NAME layering.includes COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_includes.sh)
