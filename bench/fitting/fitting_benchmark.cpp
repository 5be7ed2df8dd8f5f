// Per-frame landmark fit time (docs/performance.md, "Fitting").
//
// Synthetic frames: the named test handshapes, posed at random, with
// Gaussian noise of σ = 5 mm per axis (the accuracy setting of docs/fitting.md).
// - BM_FitCold: each frame fitted from the closed-form start.
// - BM_FitWarm: a 120-frame sequence (one handshape morphing into the next
//   while the hand turns and moves, 25 fps-like steps), each frame fitted
//   from the previous frame's fit, as fitSequence does.
// Run with --benchmark_repetitions=N to get the median over repetitions.

#include "handshape/formats/landmarks.h"

#include <benchmark/benchmark.h>

#include "synthetic.h"
#include <random>
#include <vector>

namespace handshape {
namespace {

struct Frames {
  std::vector<ObservedLandmarks> cold;
  std::vector<ObservedLandmarks> sequence;
  std::vector<HandFit> previous;  // fit of sequence[i - 1], the warm start of frame i
};

const Frames& frames(FitResidual residual) {
  static const auto make = [](FitResidual r) {
    Frames f;
    const HandModel& model = HandModel::standard();
    std::mt19937 rng(101);
    const std::vector<NamedHandshape> shapes = testing::libraryHandshapes();
    for (int k = 0; k < 4; ++k)
      for (const NamedHandshape& s : shapes)
        f.cold.push_back(
            testing::observe(testing::syntheticHand(model, s.controls, rng), 5.0, rng));
    for (const testing::SyntheticHand& h : testing::morphingHands(model, shapes, 120, rng))
      f.sequence.push_back(testing::observe(h, 5.0, rng));
    FitOptions options;
    options.residual = r;
    const std::vector<HandFit> fits = fitSequence(Fitter(model, options), f.sequence);
    f.previous.push_back(fits.front());
    for (std::size_t i = 0; i + 1 < fits.size(); ++i) f.previous.push_back(fits[i]);
    return f;
  };
  static const Frames positions = make(FitResidual::Positions);
  static const Frames bones = make(FitResidual::BoneDirections);
  return residual == FitResidual::Positions ? positions : bones;
}

FitResidual residualOf(const benchmark::State& state) {
  return state.range(0) == 0 ? FitResidual::Positions : FitResidual::BoneDirections;
}

void BM_FitCold(benchmark::State& state) {
  FitOptions options;
  options.residual = residualOf(state);
  const Fitter fitter(HandModel::standard(), options);
  const Frames& f = frames(options.residual);
  std::size_t i = 0;
  double iterations = 0;
  for (auto _ : state) {
    HandFit fit = fitter.fit(f.cold[i]);
    iterations += fit.report.iterations;
    benchmark::DoNotOptimize(fit);
    i = (i + 1) % f.cold.size();
  }
  state.SetItemsProcessed(state.iterations());
  // Solver iterations per frame: the work, independent of the machine's load.
  state.counters["solver_iterations"] =
      benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.SetLabel(options.residual == FitResidual::Positions ? "positions" : "bone_directions");
}

void BM_FitWarm(benchmark::State& state) {
  FitOptions options;
  options.residual = residualOf(state);
  const Fitter fitter(HandModel::standard(), options);
  const Frames& f = frames(options.residual);
  std::size_t i = 1;
  double iterations = 0;
  for (auto _ : state) {
    HandFit fit = fitter.fit(f.sequence[i], &f.previous[i]);
    iterations += fit.report.iterations;
    benchmark::DoNotOptimize(fit);
    i = i + 1 < f.sequence.size() ? i + 1 : 1;
  }
  state.SetItemsProcessed(state.iterations());
  // Solver iterations per frame: the work, independent of the machine's load.
  state.counters["solver_iterations"] =
      benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.SetLabel(options.residual == FitResidual::Positions ? "positions" : "bone_directions");
}

// The real recording (shared/external/tfjs-asl-hand, 325 frames at 25 fps)
// with FitOptions::mediaPipe(), as `handshape fit` runs it.
struct RealFrames {
  std::vector<ObservedLandmarks> frames;
  std::vector<HandFit> previous;
};

const RealFrames& realFrames() {
  static const RealFrames real = [] {
    RealFrames r;
    const std::string path =
        std::string(HANDSHAPE_EXTERNAL_DIR) + "/tfjs-asl-hand/asl_hand_3d.full.json";
    Result<LandmarkSequence> seq = readLandmarksFile(path);
    HANDSHAPE_ASSERT(seq.ok(), "the benchmark needs shared/external/tfjs-asl-hand");
    for (const LandmarkFrame& f : seq.value().frames) {
      ObservedLandmarks o;
      for (std::size_t i = 0; i < kLandmarkCount; ++i) {
        o.positions_mm[i] = 1000.0 * f.points[i];
        o.weights[i] = f.present[i] ? 1.0 : 0.0;
      }
      r.frames.push_back(o);
    }
    const std::vector<HandFit> fits =
        fitSequence(Fitter(HandModel::standard(), FitOptions::mediaPipe()), r.frames);
    r.previous.push_back(fits.front());
    for (std::size_t i = 0; i + 1 < fits.size(); ++i) r.previous.push_back(fits[i]);
    return r;
  }();
  return real;
}

void BM_FitRecording(benchmark::State& state) {
  const bool warm = state.range(0) == 1;
  const Fitter fitter(HandModel::standard(), FitOptions::mediaPipe());
  const RealFrames& r = realFrames();
  std::size_t i = 1;
  double iterations = 0;
  for (auto _ : state) {
    HandFit fit = fitter.fit(r.frames[i], warm ? &r.previous[i] : nullptr);
    iterations += fit.report.iterations;
    benchmark::DoNotOptimize(fit);
    i = i + 1 < r.frames.size() ? i + 1 : 1;
  }
  state.SetItemsProcessed(state.iterations());
  // Solver iterations per frame: the work, independent of the machine's load.
  state.counters["solver_iterations"] =
      benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.SetLabel(warm ? "recording, warm" : "recording, cold");
}

BENCHMARK(BM_FitCold)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FitRecording)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_FitWarm)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace handshape

BENCHMARK_MAIN();
