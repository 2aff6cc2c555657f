mearm_add_test(sim_test
  SOURCES model_test.cc scene_test.cc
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
