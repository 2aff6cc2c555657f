find_package(GTest REQUIRED)

include(GoogleTest)

# mearm_add_test(NAME SOURCES... DEPS ...): one GoogleTest binary, its cases
# registered with CTest one by one. A case that calls GTEST_SKIP is reported
# by CTest as skipped, not passed (gtest_discover_tests matches "[  SKIPPED ]"
# itself; tools/setup.sh test fails on any skip). A regex of our own here,
# "SKIPPED ]", was a trap: its unbalanced ']' swallowed every property after
# it into the regex list (TIMEOUT never applied, and "900" made a skip).
#
# A test binary compiles its files four to a unit (UNITY_BUILD): GoogleTest
# and nlohmann::json are parsed and instrumented once a unit, not once a file,
# about a third of the sanitizer build. NO_UNITY: files whose helpers share
# names (each its own kMearm, Tmp...) compile one by one.
function(mearm_add_test name)
  cmake_parse_arguments(ARG "NO_UNITY" "" "SOURCES;DEPS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main mearm::core mearm::warnings)
  mearm_glue_unoptimised(${name})
  if(NOT ARG_NO_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
  endif()
  target_compile_definitions(${name} PRIVATE MEARM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             MEARM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "${MEARM_TEST_ENV}" TIMEOUT 900
                                  ${ARG_PROPERTIES})
endfunction()

add_subdirectory(core)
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
add_subdirectory(media)
add_subdirectory(panel)
add_subdirectory(cluster)
if(MEARM_FUZZ)
  add_subdirectory(fuzz)
endif()

# The layering in the sources (the link-level check runs when CMake configures).
add_test(NAME layering.includes COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check_includes.sh)

# The adversary corpus (tests/adversary/): bad inputs and faults against the
# built commands, a fixed sixteenth of its fast cases here (a subset of the
# eighth it ran before CI neared its 30 minutes; the whole corpus: run
# run_corpus.py by hand). Cases still open are listed in known_open.txt; any
# other case that is not a clear error or accepted fails the test, and so
# does a listed case that now holds. Needs root (tmpfs full disks) and xvfb-run.
if(TARGET mearm AND TARGET mearm-view AND TARGET firmware)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME adversary.corpus
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/adversary/run_corpus.py
                     --mearm $<TARGET_FILE:mearm> --mearm-view $<TARGET_FILE:mearm-view> --firmware ${MEARM_FIRMWARE_ELF}
                     --jobs 2 --every 16 --fast --scale 3 --known ${PROJECT_SOURCE_DIR}/tests/adversary/known_open.txt)
    set_tests_properties(adversary.corpus PROPERTIES TIMEOUT 1200 ENVIRONMENT "${MEARM_TEST_ENV}" COST 400)
  endif()
endif()
