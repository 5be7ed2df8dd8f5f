// The handshape library's checks and solver, timed (docs/handshapes.md).
// The studio runs the check on every edit and the solver on request.
#include "handshape/library/contact_solver.h"
#include "handshape/library/validity.h"

#include <benchmark/benchmark.h>

namespace handshape {
namespace {

const LibraryEntry& entry(const char* name) {
  return *HandshapeLibrary::builtin().resolve(name).value();
}

void BM_CapsulesAndOverlaps(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const HandshapeControls& s = entry("s").handshape.controls;
  for (auto _ : state) benchmark::DoNotOptimize(overlaps(handCapsules(model, s)));
}
BENCHMARK(BM_CapsulesAndOverlaps);

// The full report of one entry, including its distance to all 70 others.
void BM_CheckEntry(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  const LibraryEntry& e = entry("e");
  for (auto _ : state)
    benchmark::DoNotOptimize(checkEntry(model, HandshapeLibrary::builtin(), e).valid());
}
BENCHMARK(BM_CheckEntry)->Unit(benchmark::kMicrosecond);

void BM_SolvePerturbedD(benchmark::State& state) {
  const HandModel& model = HandModel::standard();
  LibraryEntry d = entry("d");
  d.handshape.controls.thumb.spread -= 15;
  for (auto _ : state) benchmark::DoNotOptimize(solveContacts(model, d).solved);
}
BENCHMARK(BM_SolvePerturbedD)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace handshape

BENCHMARK_MAIN();
