find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
# COST: the whole-process tests start before the short unit tests (see tests/cluster).
mearm_add_test(cli_test SOURCES cli_test.cc fault_test.cc campaign_summary_test.cc readme_figures_test.cc golden_test.cc workspace_cli_test.cc sweep_cli_test.cc calibrate_errors_cli_test.cc DEPS nlohmann_json::nlohmann_json opencv_imgcodecs opencv_calib3d opencv_imgproc
               PROPERTIES COST 100)
add_dependencies(cli_test mearm)
if(TARGET mearm-view)
  add_dependencies(cli_test mearm-view)
endif()
# Optional features this build has (README "Optional features"): tests of them skip without.
if(TARGET mearm_hil AND TARGET firmware)
  target_compile_definitions(cli_test PRIVATE MEARM_TEST_HAVE_HIL=1)
endif()
