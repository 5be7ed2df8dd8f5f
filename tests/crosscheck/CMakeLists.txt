# Cross-checks against independent FK implementations (KDL, MuJoCo).
# reference_hand.cpp is also compiled into the benchmarks (bench/).
include(ReferenceKinematics)
handshape_find_reference_kinematics()

handshape_add_test(kinematics_crosscheck_test
  kinematics_crosscheck_test.cpp
  reference_hand.cpp
  LIBS handshape::kdl mujoco::mujoco)
