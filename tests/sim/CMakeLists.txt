mearm_add_test(sim_test
  SOURCES model_test.cc scene_test.cc servo_model_test.cc sim_backend_test.cc object_sleep_test.cc reduced_stepping_test.cc camera_mount_test.cc grasp_capture_test.cc error_model_test.cc workspace_test.cc
  DEPS mearm::sim mearm::kinematics)
mearm_add_test(render_test
  SOURCES render_test.cc
  DEPS mearm::sim mearm::sim_render mearm::vision mearm::kinematics opencv_imgproc)

# MuJoCo's own compiler (the loader mujoco-simulate uses) accepts every shipped
# model and scene without a warning.
find_program(MUJOCO_COMPILE mujoco-compile)
if(MUJOCO_COMPILE)
  foreach(model models/mearm/mearm.xml scenes/paper12.xml)
    string(REPLACE "/" "_" name ${model})
    # mujoco-compile asks before overwriting: remove the last output first.
    add_test(NAME mujoco_compile.${name}
             COMMAND sh -c "rm -f '${CMAKE_CURRENT_BINARY_DIR}/${name}.mjb' && '${MUJOCO_COMPILE}' '${PROJECT_SOURCE_DIR}/${model}' '${CMAKE_CURRENT_BINARY_DIR}/${name}.mjb' < /dev/null")
    set_tests_properties(mujoco_compile.${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "Done" FAIL_REGULAR_EXPRESSION "[Ww]arning|[Ee]rror")
  endforeach()
endif()

# MuJoCo's own viewer runs the paper12 scene for 6 s under Xvfb without a
# warning (MuJoCo writes warnings to MUJOCO_LOG.TXT in the working folder).
find_program(MUJOCO_SIMULATE mujoco-simulate)
find_program(XVFB_RUN xvfb-run)
if(MUJOCO_SIMULATE AND XVFB_RUN)
  set(_simdir ${CMAKE_CURRENT_BINARY_DIR}/simulate_check)
  file(MAKE_DIRECTORY ${_simdir})
  add_test(NAME mujoco_simulate.scenes_paper12.xml
           COMMAND sh -c "rm -f MUJOCO_LOG.TXT; timeout 6 '${XVFB_RUN}' -a -s '-screen 0 1280x800x24' '${MUJOCO_SIMULATE}' '${PROJECT_SOURCE_DIR}/scenes/paper12.xml' > /dev/null 2>&1; rc=$?; if [ -e MUJOCO_LOG.TXT ]; then cat MUJOCO_LOG.TXT; exit 1; fi; [ $rc -eq 124 ]"
           WORKING_DIRECTORY ${_simdir})
  set_tests_properties(mujoco_simulate.scenes_paper12.xml PROPERTIES TIMEOUT 30 RESOURCE_LOCK xvfb)
endif()
