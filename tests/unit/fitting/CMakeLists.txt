# The fitter: templated kinematics against FK, Jacobians against finite
# differences, synthetic recovery and robustness, nearest handshape, the
# handshape-fit/1 writer.
handshape_add_test(fitting_test
  templated_kinematics_test.cpp
  jacobian_test.cpp
  fitter_test.cpp
  fitter_input_test.cpp
  nearest_handshape_test.cpp
  arm_test.cpp
  fit_json_test.cpp
  LIBS handshape::fitting handshape::lexicon Ceres::ceres)
# jacobian_test checks the private residual blocks of src/fitting.
target_include_directories(fitting_test PRIVATE ${PROJECT_SOURCE_DIR}/src/fitting)
target_compile_definitions(fitting_test PRIVATE HANDSHAPE_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The real recording (tests/unit/formats/CMakeLists.txt finds it; "" when
# absent): the tests that read it skip then (tests/support/external_data.h).
target_compile_definitions(fitting_test PRIVATE HANDSHAPE_EXTERNAL_DIR="${HANDSHAPE_EXTERNAL_DIR}")
