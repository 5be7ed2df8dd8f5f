// Forward-kinematics benchmarks: this project's double-precision path, the
// same work in MuJoCo and in Orocos KDL (the cross-check's reference trees,
// tests/crosscheck/reference_hand.h), and the batched single-precision path.
// How to run and what the figures were: docs/performance.md.
//
// Every benchmark cycles through the same pre-generated array of varied
// random poses, so branch predictors and caches see a realistic mix rather
// than one pose over and over.

#include "handshape/controls/controls.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <benchmark/benchmark.h>

#include "reference_hand.h"
#include "support/random_controls.h"
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace handshape {
namespace {

// A power of two, so the cycling index is a mask; 1024 poses (128 KiB of
// controls) stay in the L2 cache like a real working set of handshapes.
constexpr std::size_t kPoseCount = 1024;

const std::vector<HandshapeControls>& poses() {
  static const std::vector<HandshapeControls> controls = [] {
    std::mt19937_64 rng(2024);
    std::vector<HandshapeControls> c(kPoseCount);
    // One in four poses has controls beyond their limits (clamped).
    for (std::size_t i = 0; i < c.size(); ++i)
      c[i] = testing::randomControls(rng, HandModel::standard().limits(), i % 4 == 0 ? 0.2 : 0.0);
    return c;
  }();
  return controls;
}

const std::vector<JointAngles>& poseAngles() {
  static const std::vector<JointAngles> angles = [] {
    std::vector<JointAngles> a;
    for (const HandshapeControls& c : poses()) a.push_back(jointAngles(HandModel::standard(), c));
    return a;
  }();
  return angles;
}

// --- This project, double precision, one pose per iteration ----------------

void BM_Handshape_ControlsToPose(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const std::vector<HandshapeControls>& controls = poses();
  HandPose pose;
  std::size_t i = 0;
  for (auto _ : state) {
    forwardKinematics(model, jointAngles(model, controls[i++ & (kPoseCount - 1)]), pose);
    benchmark::DoNotOptimize(pose);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Handshape_ControlsToPose);

void BM_Handshape_JointAnglesToPose(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const std::vector<JointAngles>& angles = poseAngles();
  HandPose pose;
  std::size_t i = 0;
  for (auto _ : state) {
    forwardKinematics(model, angles[i++ & (kPoseCount - 1)], pose);
    benchmark::DoNotOptimize(pose);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Handshape_JointAnglesToPose);

void BM_Handshape_JointAnglesOnly(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const std::vector<HandshapeControls>& controls = poses();
  std::size_t i = 0;
  for (auto _ : state) {
    JointAngles a = jointAngles(model, controls[i++ & (kPoseCount - 1)]);
    benchmark::DoNotOptimize(a);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Handshape_JointAnglesOnly);

// --- MuJoCo: mj_kinematics on the same 16 bodies and 25 hinges ---------------
// The correlations (controls → joint angles) are not MuJoCo's job, so the
// ControlsToLandmarks variants use this project's jointAngles for them.

void BM_Mujoco_ControlsToLandmarks(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const std::vector<HandshapeControls>& controls = poses();
  reference::MujocoHand mujoco(model);
  std::array<Vec3, kLandmarkCount> landmarks;
  std::size_t i = 0;
  for (auto _ : state) {
    mujoco.setJoints(jointAngles(model, controls[i++ & (kPoseCount - 1)]));
    mujoco.kinematics();
    mujoco.readLandmarks(landmarks);
    benchmark::DoNotOptimize(landmarks);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Mujoco_ControlsToLandmarks);

void BM_Mujoco_JointAnglesToLandmarks(benchmark::State& state) {
  const std::vector<JointAngles>& angles = poseAngles();
  reference::MujocoHand mujoco(HandModel::standard());
  std::array<Vec3, kLandmarkCount> landmarks;
  std::size_t i = 0;
  for (auto _ : state) {
    mujoco.setJoints(angles[i++ & (kPoseCount - 1)]);
    mujoco.kinematics();
    mujoco.readLandmarks(landmarks);
    benchmark::DoNotOptimize(landmarks);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Mujoco_JointAnglesToLandmarks);

// --- KDL: ChainFkSolverPos_recursive, one chain per digit, all 21 points ------

void BM_Kdl_ControlsToLandmarks(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const std::vector<HandshapeControls>& controls = poses();
  reference::KdlHand kdl(model);
  std::array<Vec3, kLandmarkCount> landmarks;
  std::size_t i = 0;
  for (auto _ : state) {
    kdl.landmarks(jointAngles(model, controls[i++ & (kPoseCount - 1)]), landmarks);
    benchmark::DoNotOptimize(landmarks);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Kdl_ControlsToLandmarks);

void BM_Kdl_JointAnglesToLandmarks(benchmark::State& state) {
  const std::vector<JointAngles>& angles = poseAngles();
  reference::KdlHand kdl(HandModel::standard());
  std::array<Vec3, kLandmarkCount> landmarks;
  std::size_t i = 0;
  for (auto _ : state) {
    kdl.landmarks(angles[i++ & (kPoseCount - 1)], landmarks);
    benchmark::DoNotOptimize(landmarks);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Kdl_JointAnglesToLandmarks);

// --- Batched single-precision landmarks --------------------------------------
// Argument: poses per call. 1024 poses write 252 KiB (in L2); 65536 write
// 16 MiB, which streams through memory.

void BM_Handshape_LandmarksBatch(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const auto count = static_cast<std::size_t>(state.range(0));
  std::vector<HandshapeControls> controls(count);
  for (std::size_t i = 0; i < count; ++i) controls[i] = poses()[i & (kPoseCount - 1)];
  std::vector<float> out(3 * kLandmarkCount * count);
  for (auto _ : state) {
    landmarksBatch(model, controls, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(count));
}
BENCHMARK(BM_Handshape_LandmarksBatch)->Arg(1024)->Arg(65536);

}  // namespace
}  // namespace handshape

BENCHMARK_MAIN();
