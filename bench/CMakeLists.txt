# Google Benchmark micro-benchmarks (docs/performance.md; scripts/bench.sh).
# The KDL and MuJoCo comparisons reuse the cross-check's reference trees.
find_package(benchmark REQUIRED)
include(ReferenceKinematics)
handshape_find_reference_kinematics()

add_executable(kinematics_benchmark
  kinematics_benchmark.cpp
  ${PROJECT_SOURCE_DIR}/tests/crosscheck/reference_hand.cpp)
target_include_directories(kinematics_benchmark PRIVATE
  ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/tests/crosscheck)
target_link_libraries(kinematics_benchmark PRIVATE
  handshape::handshape benchmark::benchmark handshape::kdl mujoco::mujoco)
handshape_set_warnings(kinematics_benchmark)
