// One 512x512 render of a posed hand on the machine's OpenGL (llvmpipe on a
// machine without a GPU), including skinning, upload, draw and read-back.
// Goal: <= 50 ms (docs/rendering.md, "Speed").
//   build/release/bench/render/render_benchmark

#include "handshape/mesh/hand_mesh.h"
#include "handshape/render/renderer.h"

#include <benchmark/benchmark.h>

namespace {

using namespace handshape;

void BM_Render512(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  static const HandMesh mesh = buildHandMesh(model).value();
  Result<std::unique_ptr<Renderer>> renderer = Renderer::create();
  if (!renderer) {
    state.SkipWithError(renderer.error().c_str());
    return;
  }
  Renderer& r = *renderer.value();
  r.setMesh(mesh);
  HandshapeControls c;
  c.thumb = {50, 10, 0, 0};
  for (Finger f : kFingers) c.finger(f).hook = 30;
  HandPose pose;
  poseFromControls(model, c, pose);
  const Skinner skinner(mesh.skin, bindPose(model, Side::Right));
  const Camera camera = makeCamera(model, Side::Right, {.view = View::Signer}, 512, 512);
  SkinnedVertices v;
  skinner.skin(pose, v);
  (void)r.draw(v, camera);  // compiles the shaders (llvmpipe JIT)
  for (auto _ : state) {
    skinner.skin(pose, v);
    Result<Image> image = r.draw(v, camera);
    benchmark::DoNotOptimize(image);
  }
  state.SetLabel(r.description());
}
BENCHMARK(BM_Render512)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
