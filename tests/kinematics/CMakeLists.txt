mearm_add_test(kinematics_test
  SOURCES
    fast_trig_test.cc
    forward_kinematics_test.cc
    pseudo_inverse_test.cc
    analytic_ik_test.cc
    pd_pij_test.cc
    dls_test.cc
    round_trip_test.cc
  DEPS mearm::kinematics)
