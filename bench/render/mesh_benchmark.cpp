// Skinning throughput of the hand mesh, one core (docs/rendering.md, "Speed").
// Goal: >= 300 M skinned vertices per second (positions and normals).
//   build/release/bench/render/mesh_benchmark

#include "handshape/mesh/hand_mesh.h"
#include "handshape/skinning/skinning.h"

#include <benchmark/benchmark.h>

namespace {

using namespace handshape;

const HandMesh& mesh() {
  static const HandMesh m = buildHandMesh(HandModel::standard()).value();
  return m;
}

HandPose fist() {
  HandshapeControls c;
  for (Finger f : kFingers) c.finger(f) = {0, 180, 75};
  c.thumb = {80, 100, 45, 60};
  HandPose p;
  poseFromControls(HandModel::standard(), c, p);
  return p;
}

void skinBenchmark(benchmark::State& state, SkinningMethod method) {
  const Skinner skinner(mesh().skin, bindPose(HandModel::standard(), Side::Right));
  const HandPose pose = fist();
  SkinnedVertices out;
  skinner.skin(pose, out, method);
  for (auto _ : state) {
    skinner.skin(pose, out, method);
    benchmark::DoNotOptimize(out.position[0].data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices/s"] = benchmark::Counter(static_cast<double>(skinner.vertexCount()),
                                                    benchmark::Counter::kIsIterationInvariantRate);
  state.counters["vertices"] = static_cast<double>(skinner.vertexCount());
  state.counters["runs"] = static_cast<double>(skinner.runCount());
}

void BM_SkinDualQuaternion(benchmark::State& state) {
  skinBenchmark(state, SkinningMethod::DualQuaternion);
}
void BM_SkinLinearBlend(benchmark::State& state) {
  skinBenchmark(state, SkinningMethod::LinearBlend);
}
BENCHMARK(BM_SkinDualQuaternion);
BENCHMARK(BM_SkinLinearBlend);

void BM_BuildHandMesh(benchmark::State& state) {
  for (auto _ : state) {
    Result<HandMesh> m = buildHandMesh(HandModel::standard());
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_BuildHandMesh)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
