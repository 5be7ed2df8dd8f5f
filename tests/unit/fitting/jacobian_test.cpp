// The fitter's Jacobians come from Ceres' automatic differentiation through
// the templated kinematics and the per-landmark Huber factor. Check them
// against central finite differences (ceres::GradientChecker) at random
// points away from the correlations' kinks, in both residual modes, with
// landmarks on both sides of the Huber knee (a difference step crossing the
// knee itself has a probability of about 1e-7 per landmark).

#include <gtest/gtest.h>

#include "residuals.h"
#include "synthetic.h"
#include <ceres/autodiff_cost_function.h>
#include <ceres/gradient_checker.h>
#include <cmath>
#include <memory>
#include <random>

namespace handshape {
namespace {

using fitting::ChainCost;
using fitting::ChainResidual;
using fitting::PalmCost;
using fitting::PalmResidual;

// The hand-assembled Jacobians (PalmCost, ChainCost: what the fitter uses)
// must equal the functors' autodiff ones to rounding.
constexpr double kAnalyticVsAutodiff = 1e-9;

void expectSameEvaluation(const ceres::CostFunction& analytic, const ceres::CostFunction& autodiff,
                          std::vector<double*> blocks) {
  const int m = analytic.num_residuals();
  ASSERT_EQ(m, autodiff.num_residuals());
  const std::vector<int32_t>& sizes = analytic.parameter_block_sizes();
  std::vector<std::vector<double>> ja(sizes.size()), jb(sizes.size());
  std::vector<double*> pa, pb;
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    ja[i].resize(static_cast<std::size_t>(m * sizes[i]));
    jb[i].resize(static_cast<std::size_t>(m * sizes[i]));
    pa.push_back(ja[i].data());
    pb.push_back(jb[i].data());
  }
  std::vector<double> ra(static_cast<std::size_t>(m)), rb(static_cast<std::size_t>(m));
  std::vector<const double*> params(blocks.begin(), blocks.end());
  ASSERT_TRUE(analytic.Evaluate(params.data(), ra.data(), pa.data()));
  ASSERT_TRUE(autodiff.Evaluate(params.data(), rb.data(), pb.data()));
  for (std::size_t r = 0; r < ra.size(); ++r)
    EXPECT_NEAR(ra[r], rb[r], kAnalyticVsAutodiff * (1 + std::abs(rb[r]))) << "residual " << r;
  for (std::size_t i = 0; i < sizes.size(); ++i)
    for (std::size_t k = 0; k < ja[i].size(); ++k)
      EXPECT_NEAR(ja[i][k], jb[i][k], kAnalyticVsAutodiff * (1 + std::abs(jb[i][k])))
          << "block " << i << " entry " << k;
}

// Autodiff and finite differences agree to ~1e-9 on large entries; small
// entries of a row whose other terms are ~100 mm lose digits to cancellation
// in the differences. 1e-5 relative still catches any wrong derivative (a
// dropped term or a wrong sign is off by 1e-2 or more).
constexpr double kJacobianRelativePrecision = 1e-5;
constexpr double kHuberScaleMm = 15.0;

bool nearKink(const HandshapeControls& c) {
  auto near = [](double a, double b) { return std::abs(a - b) < 1.0; };
  for (int i = 0; i < kControlCount; ++i) {  // the clamps at the range bounds
    const RangeDeg r = controlRange(HandModel::standard().limits(), static_cast<Control>(i));
    if (near(get(c, static_cast<Control>(i)), r.min) ||
        near(get(c, static_cast<Control>(i)), r.max))
      return true;
  }
  if (near(c.thumb.spread, 58.0) || near(c.thumb.bend, 0.0) || near(c.thumb.bend, 20.0))
    return true;
  for (const FingerControls& f : c.fingers)
    if (near(f.spread, 0.0) || near(f.bend, 90.0) || near(f.bend - 90.0, f.hook) || f.hook < 1.0)
      return true;
  return false;
}

struct Point {
  fitting::SharedRotation rotation;  // the anchor
  double w[3], t[3], s[1];
  HandshapeControls controls;
  std::array<Vec3, kLandmarkCount> observed;
};

Point randomPoint(std::mt19937& rng) {
  const HandModel& model = HandModel::standard();
  Point p;
  do {
    p.controls = testing::randomControls(rng, model.limits());
  } while (nearKink(p.controls));
  const testing::SyntheticHand h = testing::syntheticHand(model, p.controls, rng);
  // The hand's rotation as w = a rotation vector of up to ~0.7 rad about an
  // anchor: the derivatives of Exp(w) are checked away from w = 0 too.
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  for (double& wi : p.w) wi = u(rng);
  p.rotation.setAnchor(fitting::rotationFromVector(p.w).transpose() * h.root.rotation);
  for (int i = 0; i < 3; ++i) p.t[i] = h.root.translation[i];
  p.s[0] = h.scale;
  // Observations 0-40 mm away: some landmarks inside the Huber zone, some beyond.
  std::normal_distribution<double> n(0.0, 12.0);
  for (std::size_t i = 0; i < kLandmarkCount; ++i)
    p.observed[i] = h.landmarks[i] + testing::drawVec3(n, rng);
  return p;
}

void expectJacobiansMatch(const ceres::CostFunction& cost, std::vector<double*> blocks) {
  // GradientChecker differentiates with Ridders' extrapolation, whose first
  // step is 1% of each parameter by default: wide enough to cross the Huber
  // knee or a correlation kink and spoil the estimate. Start it small.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-6;
  ceres::GradientChecker checker(
      &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
  std::vector<const double*> params(blocks.begin(), blocks.end());
  // Probe's results hold Eigen matrices allocated inside libceres. Under
  // AddressSanitizer Eigen stops trusting malloc's alignment (Memory.h:
  // !defined(__SANITIZE_ADDRESS__)) and frees them with its own aligned
  // free, which does not match libceres' plain malloc. So probe without
  // results, and fetch the log only to explain a failure.
  if (!checker.Probe(params.data(), kJacobianRelativePrecision, nullptr)) {
    ceres::GradientChecker::ProbeResults results;
    checker.Probe(params.data(), kJacobianRelativePrecision, &results);
    ADD_FAILURE() << results.error_log;
  }
}

TEST(FitterJacobians, PalmBlockMatchesFiniteDifferences) {
  std::mt19937 rng(11);
  const HandModel& model = HandModel::standard();
  HandPose rest;
  poseFromControls(model, HandshapeControls{}, rest);
  for (int trial = 0; trial < 25; ++trial) {
    Point p = randomPoint(rng);
    auto* functor = new PalmResidual;
    for (std::size_t i = 0; i < 6; ++i) {
      const auto l = static_cast<std::size_t>(PalmResidual::kLandmarks[i]);
      functor->model_mm[i] = rest.landmarks[l];
      functor->observed_mm[i] = p.observed[l];
      functor->sqrt_weight[i] = 0.5 + 0.1 * static_cast<double>(i);
    }
    functor->huber_scale = kHuberScaleMm;
    functor->rotation = &p.rotation;
    const PalmCost analytic(*functor);
    ceres::AutoDiffCostFunction<PalmResidual, 18, 3, 3, 1> cost(functor);
    expectJacobiansMatch(cost, {p.w, p.t, p.s});
    expectJacobiansMatch(analytic, {p.w, p.t, p.s});
    expectSameEvaluation(analytic, cost, {p.w, p.t, p.s});
  }
}

template <bool kThumb>
void checkChains(bool bone_directions, unsigned seed) {
  std::mt19937 rng(seed);
  const HandModel& model = HandModel::standard();
  for (int trial = 0; trial < 25; ++trial) {
    Point p = randomPoint(rng);
    const int chains = kThumb ? 1 : 4;
    for (int chain = 0; chain < chains; ++chain) {
      auto* functor = new ChainResidual<kThumb>;
      functor->limits = &model.limits();
      functor->bone_directions = bone_directions;
      functor->huber_scale = kHuberScaleMm;
      functor->rotation = &p.rotation;
      int l0 = 1;
      double controls[4];
      if constexpr (kThumb) {
        functor->thumb = &model.thumb();
        controls[0] = p.controls.thumb.spread;
        controls[1] = p.controls.thumb.bend;
        controls[2] = p.controls.thumb.mcp;
        controls[3] = p.controls.thumb.ip;
      } else {
        const Finger f = kFingers[static_cast<std::size_t>(chain)];
        functor->finger = &model.finger(f);
        l0 = static_cast<int>(mcpLandmark(f));
        controls[0] = p.controls.finger(f).spread;
        controls[1] = p.controls.finger(f).bend;
        controls[2] = p.controls.finger(f).hook;
      }
      for (std::size_t k = 0; k < 3; ++k) {
        const auto l = static_cast<std::size_t>(l0) + k + 1;
        // Bone mode: a direction at some model-like length (30 mm).
        functor->target[k] = bone_directions
                                 ? Vec3((p.observed[l] - p.observed[l - 1]).normalized() * 30.0)
                                 : p.observed[l];
        functor->sqrt_weight[k] = 1.0 - 0.2 * static_cast<double>(k);
      }
      const ChainCost<kThumb> analytic(*functor);
      ceres::AutoDiffCostFunction<ChainResidual<kThumb>, 9, 3, 3, 1, kThumb ? 4 : 3> cost(functor);
      expectJacobiansMatch(cost, {p.w, p.t, p.s, controls});
      expectJacobiansMatch(analytic, {p.w, p.t, p.s, controls});
      expectSameEvaluation(analytic, cost, {p.w, p.t, p.s, controls});
    }
  }
}

TEST(FitterJacobians, FingerChainsMatchFiniteDifferences) {
  checkChains<false>(false, 12);
  checkChains<false>(true, 13);
}

TEST(FitterJacobians, ThumbChainMatchesFiniteDifferences) {
  checkChains<true>(false, 14);
  checkChains<true>(true, 15);
}

}  // namespace
}  // namespace handshape
