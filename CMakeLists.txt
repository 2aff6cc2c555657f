cmake_minimum_required(VERSION 3.22)
project(mearm_twin VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MEARM_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(MEARM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MEARM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(MEARM_FUZZ "Build the libFuzzer targets (the frame decoder, layouts, YAML files, campaign CSVs; clang) and run them in CTest" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MearmCompileOptions)

# Where the shipped models, scenes and configs live (the CLI's defaults).
set(MEARM_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(firmware)
add_subdirectory(src)

# Every test (and every program it starts) runs with these.
set(MEARM_TEST_ENV "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp:print_suppressions=0")

if(MEARM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MEARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The layering of the README's Layout section, checked now; and a test that
# nothing below the app includes the app's headers.
include(MearmLayering)
mearm_check_layering()
