// The landmark fitter (docs/fitting.md): Ceres' trust-region solver over the
// 16 controls (bounded by their ranges, controls.h controlRange), a rigid
// transform (a rotation vector about an anchor orientation, residuals.h;
// translation in mm) and a uniform scale (bounded by FitOptions' hand-length
// range).
//
// A left hand is fitted as a right hand: the observations are reflected
// through the world's y-z plane (S = diag(-1, 1, 1)), a right hand is fitted,
// and the result is reflected back. With the model's mirror M = diag(1, -1, 1)
// (docs/conventions.md, "Left hand"), a left hand seen at R_L, t is a right hand seen at
// R_R = S R_L M, t_R = S t, and R_L = S R_R M; both are proper rotations.

#include "handshape/fitting/fitter.h"

#include "handshape/core/assert.h"
#include "handshape/core/statistics.h"
#include "handshape/fitting/templated_kinematics.h"
#include "handshape/kinematics/forward_kinematics.h"

#include <Eigen/Geometry>

#include "residuals.h"
#include <algorithm>
#include <ceres/autodiff_cost_function.h>
#include <ceres/iteration_callback.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <cmath>
#include <cstdio>
#include <memory>

namespace handshape {
namespace {

using fitting::ChainResidual;
using fitting::PalmResidual;

// Palm landmarks in chain order: wrist, thumb CMC, index..pinky MCP.
constexpr std::array<int, 6> kPalmLandmarks = PalmResidual::kLandmarks;
constexpr int kThumbFirst = 1;  // thumb CMC; MCP, IP, tip follow

int chainFirstLandmark(int chain) {  // chain 0 = thumb, 1..4 = index..pinky
  return chain == 0 ? kThumbFirst
                    : static_cast<int>(mcpLandmark(kFingers[static_cast<std::size_t>(chain - 1)]));
}

Vec3 mirrorX(const Vec3& v) { return {-v.x(), v.y(), v.z()}; }
// A left hand's palm frame is the right's mirrored through its x-z plane
// (docs/conventions.md, "Left hand").
Vec3 leftPalmFromRight(const Vec3& v) { return {v.x(), -v.y(), v.z()}; }

// R_L <-> R_R (see the file comment): S R M, an involution.
Mat3 mirrorRotation(const Mat3& r) {
  Mat3 m = r;
  m.row(0) *= -1.0;  // S · R
  m.col(1) *= -1.0;  // · M
  return m;
}

// The fit state in the right-hand frame, laid out as Ceres parameter blocks.
// The orientation is q; in a problem the rotation block is w, a rotation
// vector relative to the problem's anchor (residuals.h, SharedRotation),
// which runSolver keeps at q with w = 0 between solves.
struct State {
  double q[4] = {1, 0, 0, 0};  // w, x, y, z
  double w[3] = {0, 0, 0};
  double t[3] = {0, 0, 0};
  double s[1] = {1};
  double thumb[4] = {10, 0, 0, 0};
  double fingers[4][3] = {};
  double* chain(int c) { return c == 0 ? thumb : fingers[c - 1]; }
  const double* chain(int c) const { return c == 0 ? thumb : fingers[c - 1]; }
};

State stateFrom(const HandshapeControls& controls, const Mat3& rotation, const Vec3& t, double s) {
  State st;
  const Quat q(rotation);
  st.q[0] = q.w();
  st.q[1] = q.x();
  st.q[2] = q.y();
  st.q[3] = q.z();
  for (int i = 0; i < 3; ++i) st.t[i] = t[i];
  st.s[0] = s;
  st.thumb[0] = controls.thumb.spread;
  st.thumb[1] = controls.thumb.bend;
  st.thumb[2] = controls.thumb.mcp;
  st.thumb[3] = controls.thumb.ip;
  for (std::size_t f = 0; f < 4; ++f) {
    st.fingers[f][0] = controls.fingers[f].spread;
    st.fingers[f][1] = controls.fingers[f].bend;
    st.fingers[f][2] = controls.fingers[f].hook;
  }
  return st;
}

HandshapeControls controlsFrom(const State& st) {
  HandshapeControls c;
  c.thumb = {st.thumb[0], st.thumb[1], st.thumb[2], st.thumb[3]};
  for (std::size_t f = 0; f < 4; ++f)
    c.fingers[f] = {st.fingers[f][0], st.fingers[f][1], st.fingers[f][2]};
  return c;
}

double clampToRange(const JointLimits& limits, Control c, double v) {
  return controlRange(limits, c).clamp(v);
}

// Signed angle from a to b about axis (right-hand rule), degrees.
double signedAngleDeg(const Vec3& a, const Vec3& b, const Vec3& axis) {
  return toDegrees(std::atan2(a.cross(b).dot(axis), a.dot(b)));
}

}  // namespace

// ---------------------------------------------------------------------------
// Plain data

ObservedLandmarks ObservedLandmarks::allPresent(
    const std::array<Vec3, kLandmarkCount>& positions_mm) {
  ObservedLandmarks o;
  o.positions_mm = positions_mm;
  o.weights.fill(1.0);
  return o;
}

int ObservedLandmarks::presentCount() const {
  return static_cast<int>(
      std::count_if(weights.begin(), weights.end(), [](double w) { return w > 0; }));
}

std::string_view name(FitStart s) {
  switch (s) {
    case FitStart::Cold:
      return "cold";
    case FitStart::Warm:
      return "warm";
    case FitStart::ClosedFormInstead:
      return "closed-form instead of warm";
  }
  return "unknown";
}

std::string_view name(FitTermination t) {
  switch (t) {
    case FitTermination::Converged:
      return "converged";
    case FitTermination::NoConvergence:
      return "no_convergence";
    case FitTermination::InsufficientLandmarks:
      return "insufficient_landmarks";
    case FitTermination::Failure:
      return "failure";
  }
  return "unknown";
}

bool FitOptions::isValid(std::string* why) const {
  auto fail = [why](const char* message) {
    if (why != nullptr) *why = message;
    return false;
  };
  if (!(std::isfinite(huber_scale_mm) && huber_scale_mm >= 0))
    return fail("huber_scale_mm must be >= 0 (0 disables the robust loss)");
  if (!(std::isfinite(min_hand_length_mm) && min_hand_length_mm > 0))
    return fail("min_hand_length_mm must be a positive number");
  if (!(std::isfinite(max_hand_length_mm) && max_hand_length_mm > min_hand_length_mm))
    return fail("max_hand_length_mm must be greater than min_hand_length_mm");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  for (const Vec3& offset : palm_landmark_offset_per_hl)
    if (!(offset.allFinite() && offset.norm() <= 0.5))
      return fail("palm_landmark_offset_per_hl must be finite, at most half a hand length");
  if (!(std::isfinite(function_tolerance) && function_tolerance > 0))
    return fail("function_tolerance must be positive");
  if (!(std::isfinite(parameter_tolerance) && parameter_tolerance > 0))
    return fail("parameter_tolerance must be positive");
  if (min_landmarks < 3 || min_landmarks > kLandmarkCount)
    return fail("min_landmarks must be between 3 and 21");
  if (!(std::isfinite(proximal_bone_weight) && proximal_bone_weight >= 0 &&
        proximal_bone_weight <= 1))
    return fail("proximal_bone_weight must be in [0, 1]");
  if (!(std::isfinite(cold_restart_rms_mm) && cold_restart_rms_mm >= 0))
    return fail("cold_restart_rms_mm must be >= 0 (0 disables cold restarts)");
  if (!(std::isfinite(arm.min_elbow_bend_deg) && arm.min_elbow_bend_deg >= 0 &&
        arm.min_elbow_bend_deg < 180))
    return fail("arm.min_elbow_bend_deg must be in [0, 180) degrees");
  if (!(std::isfinite(arm.min_forearm_length_mm) && arm.min_forearm_length_mm > 0))
    return fail("arm.min_forearm_length_mm must be a positive number");
  return true;
}

bool FitReport::usable() const {
  return termination == FitTermination::Converged || termination == FitTermination::NoConvergence;
}

namespace {
std::vector<double> presentResiduals(const FitReport& r) {
  std::vector<double> v;
  for (const std::optional<double>& d : r.residual_mm)
    if (d) v.push_back(*d);
  return v;
}
}  // namespace

double FitReport::medianResidualMm() const { return percentile(presentResiduals(*this), 0.5); }

double FitReport::percentileResidualMm(double p) const {
  return percentile(presentResiduals(*this), p);
}

double FitReport::rmsResidualMm() const {
  const std::vector<double> v = presentResiduals(*this);
  if (v.empty()) return 0.0;
  double sum = 0;
  for (double d : v) sum += d * d;
  return std::sqrt(sum / static_cast<double>(v.size()));
}

std::string FitReport::briefReport() const {
  char buffer[256];
  const std::string_view what = name(termination);
  if (!usable()) {
    std::snprintf(buffer, sizeof buffer, "%.*s: %s", static_cast<int>(what.size()), what.data(),
                  message.c_str());
    return buffer;
  }
  std::snprintf(
      buffer, sizeof buffer,
      "%.*s in %d iterations (%s), cost %.4g -> %.4g, residual median %.1f mm, max %.1f mm",
      static_cast<int>(what.size()), what.data(), iterations, std::string(name(start)).c_str(),
      initial_cost, final_cost, medianResidualMm(), percentileResidualMm(1.0));
  return buffer;
}

std::array<Vec3, kLandmarkCount> HandFit::landmarks(const HandModel& model, Side side) const {
  HandPose pose;
  poseFromControls(model, controls, pose, nullptr, {.side = side});
  std::array<Vec3, kLandmarkCount> out;
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = root.apply(scale * pose.landmarks[i]);
  return out;
}

// ---------------------------------------------------------------------------
// Fitter

namespace {

// Everything about one frame in the right-hand frame.
struct Frame {
  std::array<Vec3, kLandmarkCount> obs;  // mirrored for a left hand
  std::array<double, kLandmarkCount> w;
  bool present(int l) const { return w[static_cast<std::size_t>(l)] > 0; }
  const Vec3& at(int l) const { return obs[static_cast<std::size_t>(l)]; }
};

Frame rightHandFrame(const ObservedLandmarks& o, Side side) {
  Frame f;
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    HANDSHAPE_ASSERT(std::isfinite(o.weights[i]) && o.weights[i] >= 0,
                     "landmark weights must be finite and >= 0");
    f.w[i] = o.weights[i];
    HANDSHAPE_ASSERT(f.w[i] == 0 || o.positions_mm[i].allFinite(),
                     "present landmarks must be finite (give missing ones weight 0)");
    f.obs[i] = side == Side::Left ? mirrorX(o.positions_mm[i]) : o.positions_mm[i];
  }
  return f;
}

int palmPresent(const Frame& f) {
  int n = 0;
  for (int l : kPalmLandmarks) n += f.present(l) ? 1 : 0;
  return n;
}

std::array<Vec3, kLandmarkCount> modelLandmarks(const HandModel& model,
                                                const HandshapeControls& controls) {
  HandPose pose;
  poseFromControls(model, controls, pose);
  return pose.landmarks;
}

// FitOptions::palm_landmark_offset_per_hl in the model's millimetres (right
// hand, scale 1), per landmark: zero off the palm.
std::array<Vec3, kLandmarkCount> palmOffsetsMm(const HandModel& model, const FitOptions& options) {
  std::array<Vec3, kLandmarkCount> out = detail::zeroPositions();
  for (std::size_t i = 0; i < kPalmLandmarks.size(); ++i)
    out[static_cast<std::size_t>(kPalmLandmarks[i])] =
        options.palm_landmark_offset_per_hl[i] * model.handLength();
  return out;
}

// Where the fit expects the palm landmarks at rest: joint centre + offset.
std::array<Vec3, kLandmarkCount> expectedRestLandmarks(const HandModel& model,
                                                       const FitOptions& options) {
  std::array<Vec3, kLandmarkCount> rest = modelLandmarks(model, HandshapeControls{});
  const std::array<Vec3, kLandmarkCount> offsets = palmOffsetsMm(model, options);
  for (std::size_t l = 0; l < rest.size(); ++l) rest[l] += offsets[l];
  return rest;
}

}  // namespace

namespace {

// Each finger's bend-plane normal (the y axis of R_x(radiation + spread) ·
// R_z(q + twist(spread))) at every whole degree of the spread range.
SpreadAxes makeSpreadAxes(const HandModel& model) {
  SpreadAxes axes;
  const JointLimits& limits = model.limits();
  for (Finger finger : kFingers) {
    const FingerGeometry& g = model.finger(finger);
    for (double sp = limits.finger_mcp_spread.min; sp <= limits.finger_mcp_spread.max; sp += 1.0) {
      FingerControls probe;
      probe.spread = sp;
      const FingerJoints j = fingerJoints(limits, probe);
      axes[index(finger)].push_back(fitting::detail::rotationXZY(g.radiation + j.mcp_spread,
                                                                 g.convergence_twist + j.mcp_twist,
                                                                 0.0)
                                        .col(1));
    }
  }
  return axes;
}

// Each chain's controls read off the observed landmarks, given the palm's
// pose (right-hand frame): the closed-form part of the cold start, and the
// alternative start of the finger-branch check in solveFrame.
HandshapeControls readControls(const HandModel& model, const SpreadAxes& spread_axes,
                               const std::array<Vec3, kLandmarkCount>& palm_offsets_mm,
                               const Frame& f, const Mat3& rotation, const Vec3& translation,
                               double scale) {
  const JointLimits& limits = model.limits();
  const std::array<Vec3, kLandmarkCount> rest = modelLandmarks(model, HandshapeControls{});
  // Observed landmarks in the palm frame at the model's size.
  auto palm = [&](int l) -> Vec3 { return rotation.transpose() * (f.at(l) - translation) / scale; };
  // A chain's root: the observed palm landmark less the tracker's offset,
  // i.e. where the joint centre is.
  auto base = [&](int l) -> Vec3 {
    const auto k = static_cast<std::size_t>(l);
    return f.present(l) ? Vec3(palm(l) - palm_offsets_mm[k]) : rest[k];
  };

  HandshapeControls c;
  // Thumb: the metacarpal's direction gives θ and φ (forward_kinematics.cpp:
  // it points along (sin θ sin φ, cos θ sin φ, cos φ)); the hinges are the
  // signed angles between successive bones about the MCP axis.
  {
    const int l0 = kThumbFirst;
    if (f.present(l0 + 1)) {
      const Vec3 d1 = (palm(l0 + 1) - base(l0)).normalized();
      c.thumb.spread = clampToRange(limits, Control::ThumbSpread,
                                    toDegrees(std::acos(std::clamp(d1.z(), -1.0, 1.0))));
      c.thumb.bend =
          clampToRange(limits, Control::ThumbBend, toDegrees(std::atan2(d1.x(), d1.y())));
      const ThumbJoints j = thumbJoints(limits, c.thumb);
      const Mat3 r = fitting::detail::rotationZXZ(-j.cmc_bend, -j.cmc_spread,
                                                  model.thumb().rest_twist + j.cmc_twist);
      const Vec3 axis = r.col(1);
      if (f.present(l0 + 2)) {
        const Vec3 d2 = (palm(l0 + 2) - palm(l0 + 1)).normalized();
        c.thumb.mcp = clampToRange(limits, Control::ThumbMcp, signedAngleDeg(d1, d2, axis));
        if (f.present(l0 + 3)) {
          const Vec3 d3 = (palm(l0 + 3) - palm(l0 + 2)).normalized();
          c.thumb.ip = clampToRange(limits, Control::ThumbIp, signedAngleDeg(d2, d3, axis));
        }
      }
    }
  }
  // Fingers: the three bones of a finger lie in its bend plane, the x-z plane
  // of R_x(radiation + spread) · R_z(q + twist(spread)) (forward_kinematics.cpp),
  // whatever its MCP, PIP and DIP angles. So the spread is the one whose
  // plane best contains the observed bones (a 1° scan over the range, refined
  // by a parabola; a small pull toward 0 breaks the tie of a finger pointing
  // along the spread axis), and the joint angles are the bones' angles in
  // that plane. The controls give PIP = max(bend - 90, hook) and DIP = 2/3
  // hook (§3.3, §4): a PIP beyond 1.5 × DIP with the MCP near its limit is
  // bend past 90; otherwise hook takes the mean of what PIP and DIP say.
  for (Finger finger : kFingers) {
    const FingerGeometry& g = model.finger(finger);
    const int l0 = static_cast<int>(mcpLandmark(finger));
    if (!f.present(l0 + 1)) continue;
    FingerControls& fc = c.finger(finger);
    std::array<Vec3, 3> bones;
    int bone_count = 1;
    bones[0] = (palm(l0 + 1) - base(l0)).normalized();
    for (int k = 2; k <= 3 && f.present(l0 + k) && f.present(l0 + k - 1); ++k)
      bones[static_cast<std::size_t>(bone_count++)] =
          (palm(l0 + k) - palm(l0 + k - 1)).normalized();
    auto frameFor = [&](double spread_deg) {
      FingerControls probe;
      probe.spread = spread_deg;
      const FingerJoints j = fingerJoints(limits, probe);
      return fitting::detail::rotationXZY(g.radiation + j.mcp_spread,
                                          g.convergence_twist + j.mcp_twist, 0.0);
    };
    // Scores at the whole degrees of the range, from the precomputed axes.
    const std::vector<Vec3>& axes = spread_axes[index(finger)];
    auto score = [&](std::size_t i) {
      const double spread_deg = limits.finger_mcp_spread.min + static_cast<double>(i);
      double sum = 1e-7 * spread_deg * spread_deg;
      for (int k = 0; k < bone_count; ++k)
        sum += std::pow(axes[i].dot(bones[static_cast<std::size_t>(k)]), 2);
      return sum;
    };
    std::size_t best_i = 0;
    double best_score = score(0);
    for (std::size_t i = 1; i < axes.size(); ++i)
      if (const double v = score(i); v < best_score) best_i = i, best_score = v;
    double best = limits.finger_mcp_spread.min + static_cast<double>(best_i);
    if (best_i > 0 && best_i + 1 < axes.size()) {
      const double lo = score(best_i - 1), hi = score(best_i + 1);
      const double curvature = lo - 2.0 * best_score + hi;
      if (curvature > 0) best += std::clamp(0.5 * (lo - hi) / curvature, -1.0, 1.0);
    }
    fc.spread = best;
    const Mat3 r0 = frameFor(best);
    const Vec3 axis = r0.col(1);
    const double mcp_bend = toDegrees(std::atan2(r0.col(0).dot(bones[0]), r0.col(2).dot(bones[0])));
    fc.bend = mcp_bend;
    double pip = 0, dip = 0;
    if (bone_count >= 2) pip = signedAngleDeg(bones[0], bones[1], axis);
    if (bone_count >= 3) dip = signedAngleDeg(bones[1], bones[2], axis);
    const bool have_dip = bone_count >= 3;
    const double hook_from_dip = 1.5 * dip;
    if (have_dip && mcp_bend > 75.0 && pip > hook_from_dip + 1.0) {
      fc.hook = std::clamp(hook_from_dip, 0.0, limits.finger_pip.max);
      fc.bend = 90.0 + pip;
    } else {
      fc.hook =
          std::clamp(have_dip ? 0.5 * (pip + hook_from_dip) : pip, 0.0, limits.finger_pip.max);
    }
    fc.bend = clampToRange(limits, static_cast<Control>(5 + 3 * static_cast<int>(finger)), fc.bend);
  }
  return c;
}

}  // namespace

Fitter::Fitter(const HandModel& model, const FitOptions& options)
    : model_(model), options_(options), spread_axes_(makeSpreadAxes(model)) {
  std::string why;
  HANDSHAPE_ASSERT(options.isValid(&why), "Fitter: invalid FitOptions (check isValid first)");
}

HandFit Fitter::coldStart(const ObservedLandmarks& observed) const {
  // Closed-form start: (1) a similarity (Umeyama) from the model's palm
  // landmarks, which no control moves, to the observed ones; (2) in the palm
  // frame so found, each chain's joint angles read off its landmarks.
  const Frame f = rightHandFrame(observed, options_.side);
  const std::array<Vec3, kLandmarkCount> rest = expectedRestLandmarks(model_, options_);
  std::vector<int> used;
  for (int l : kPalmLandmarks)
    if (f.present(l)) used.push_back(l);
  HANDSHAPE_ASSERT(used.size() >= 3, "coldStart needs 3 palm landmarks (checked by fit)");
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(used.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(used.size()));
  for (std::size_t i = 0; i < used.size(); ++i) {
    src.col(static_cast<Eigen::Index>(i)) = rest[static_cast<std::size_t>(used[i])];
    dst.col(static_cast<Eigen::Index>(i)) = f.at(used[i]);
  }
  const Eigen::Matrix4d sim = Eigen::umeyama(src, dst, true);
  double scale = sim.block<3, 1>(0, 0).norm();
  const Mat3 rotation = sim.block<3, 3>(0, 0) / scale;
  const Vec3 translation = sim.block<3, 1>(0, 3);
  scale = std::clamp(scale, options_.min_hand_length_mm / model_.handLength(),
                     options_.max_hand_length_mm / model_.handLength());

  HandFit start;
  start.controls = readControls(model_, spread_axes_, palmOffsetsMm(model_, options_), f, rotation,
                                translation, scale);
  const bool left = options_.side == Side::Left;
  start.root = {left ? mirrorRotation(rotation) : rotation,
                left ? mirrorX(translation) : translation};
  start.scale = scale;
  return start;
}

namespace {

// The controls' bounds as an active set.
//
// Ceres keeps a bounded parameter in range by clamping the step (its Plus
// projects onto the bounds), but judges the step by the decrease its
// quadratic model predicted for the unclamped one. A control pressing
// against its limit (a hook at 0, a thumb MCP at 55) therefore makes every
// step look worse than predicted: the trust region shrinks and the other
// controls crawl, 20-30 iterations where 3-5 do (docs/fitting.md, "Bounds").
// So a control at a bound whose cost gradient points out of its range is
// held there (SubsetManifold) while the rest are solved; a solve stops early
// when a free control reaches a bound, and every held control is checked
// again at the solution and released if its gradient points back into the
// range. The result is a KKT point of the bounded problem, as Ceres' own
// bounds would give, reached in fewer iterations.

// Which controls of each chain are held at a bound.
using HeldControls = std::array<std::array<bool, 4>, 5>;

int chainSize(int chain) { return chain == 0 ? 4 : 3; }
// The range of a chain's k-th control (State's layout: thumb, then fingers).
RangeDeg chainControlRange(const JointLimits& limits, int chain, int k) {
  return controlRange(limits, static_cast<Control>(chain == 0 ? k : 4 + 3 * (chain - 1) + k));
}

// The cost's gradient with respect to one chain's controls, and the
// diagonal of its Gauss-Newton Hessian: only that chain's residual block
// depends on them, so they are J^T r and the squared column norms of J.
struct ChainSlope {
  std::array<double, 4> gradient{};
  std::array<double, 4> curvature{};
};

ChainSlope chainSlope(const ceres::CostFunction& cost, const State& st, int chain) {
  const int n = chainSize(chain);
  double residuals[9];
  double jacobian[9 * 4];
  const double* params[4] = {st.w, st.t, st.s, st.chain(chain)};
  double* jacobians[4] = {nullptr, nullptr, nullptr, jacobian};
  ChainSlope slope;
  if (!cost.Evaluate(params, residuals, jacobians)) return slope;
  for (int k = 0; k < n; ++k)
    for (int r = 0; r < 9; ++r) {
      const double j = jacobian[r * n + k];
      slope.gradient[static_cast<std::size_t>(k)] += j * residuals[r];
      slope.curvature[static_cast<std::size_t>(k)] += j * j;
    }
  return slope;
}

// The held set at st: every control at a bound whose gradient points out of
// its range (moving into the range would raise the cost to first order).
// *release_gain (if given) estimates what releasing the controls of `held`
// that no longer push outward would gain: Σ g² / (2 H), the decrease of a
// Newton step along each alone.
HeldControls heldAt(const JointLimits& limits,
                    const std::array<const ceres::CostFunction*, 5>& chain_costs, const State& st,
                    const HeldControls& held = {}, double* release_gain = nullptr) {
  HeldControls next{};
  double gain = 0;
  for (int chain = 0; chain < 5; ++chain) {
    const auto c = static_cast<std::size_t>(chain);
    const double* x = st.chain(chain);
    std::optional<ChainSlope> slope;
    for (int k = 0; k < chainSize(chain); ++k) {
      const auto i = static_cast<std::size_t>(k);
      const RangeDeg r = chainControlRange(limits, chain, k);
      const bool at_min = x[k] <= r.min, at_max = x[k] >= r.max;
      if (!at_min && !at_max) continue;
      if (!slope) slope = chainSlope(*chain_costs[c], st, chain);
      const double g = slope->gradient[i];
      next[c][i] = (at_min && g > 0) || (at_max && g < 0);
      if (held[c][i] && !next[c][i] && slope->curvature[i] > 0)
        gain += g * g / (2.0 * slope->curvature[i]);
    }
  }
  if (release_gain != nullptr) *release_gain = gain;
  return next;
}

// The cost at st (½ Σ of the squared residuals of every block), straight
// from the residual blocks.
double costAt(const ceres::CostFunction* palm_cost,
              const std::array<const ceres::CostFunction*, 5>& chain_costs, const State& st) {
  double residuals[18];
  double cost = 0;
  auto add = [&](const ceres::CostFunction& f, const double* const* params) {
    const bool ok = f.Evaluate(params, residuals, nullptr);
    HANDSHAPE_ASSERT(ok, "the residual blocks always evaluate");
    for (int i = 0; i < f.num_residuals(); ++i) cost += 0.5 * residuals[i] * residuals[i];
  };
  const double* palm_params[3] = {st.w, st.t, st.s};
  add(*palm_cost, palm_params);
  for (int chain = 0; chain < 5; ++chain) {
    const double* params[4] = {st.w, st.t, st.s, st.chain(chain)};
    add(*chain_costs[static_cast<std::size_t>(chain)], params);
  }
  return cost;
}

// Ends a solve early, for either of two reasons.
// - A control that is not held reaches a bound: from there Ceres would crawl
//   (see above) until the held set is updated.
// - kMaxRejectedInARow steps in a row were rejected. The quadratic model is
//   then wrong at the current point, mostly because a finger sits on
//   a kink of its correlations (MCP = min(bend, 90), PIP = max(bend - 90,
//   hook), §4), where the Jacobian is one-sided. Ceres would go on halving
//   the radius until a step is short enough not to cross the kink, and then
//   stop on the function tolerance: 6-10 rejected steps for a gain below
//   1% of the cost (docs/fitting.md, "Solver").
class EndSolveEarly : public ceres::IterationCallback {
 public:
  // Three in a row also ended the slow valley of frame 85 of the real
  // recording at a cost of 430 where going on reaches 297; four do not.
  static constexpr int kMaxRejectedInARow = 4;

  EndSolveEarly(const JointLimits& limits, const HeldControls& held, const State& st,
                bool stop_at_new_bound)
      : limits_(limits), held_(held), st_(st), stop_at_new_bound_(stop_at_new_bound) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration == 0) return ceres::SOLVER_CONTINUE;
    if (!it.step_is_successful) {
      if (++rejected_in_a_row_ < kMaxRejectedInARow) return ceres::SOLVER_CONTINUE;
      ended_on_rejections_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    rejected_in_a_row_ = 0;
    if (!stop_at_new_bound_) return ceres::SOLVER_CONTINUE;
    for (int chain = 0; chain < 5; ++chain) {
      const double* x = st_.chain(chain);
      for (int k = 0; k < chainSize(chain); ++k) {
        if (held_[static_cast<std::size_t>(chain)][static_cast<std::size_t>(k)]) continue;
        const RangeDeg r = chainControlRange(limits_, chain, k);
        if (x[k] <= r.min || x[k] >= r.max) {
          reached_bound_ = true;
          return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
        }
      }
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool reachedBound() const { return reached_bound_; }
  bool endedOnRejections() const { return ended_on_rejections_; }

 private:
  const JointLimits& limits_;
  const HeldControls& held_;
  const State& st_;  // Ceres updates it every iteration (update_state_every_iteration)
  bool stop_at_new_bound_;
  int rejected_in_a_row_ = 0;
  bool reached_bound_ = false;
  bool ended_on_rejections_ = false;
};

void applyHeld(ceres::Problem& problem, State& st, const HeldControls& held) {
  for (int chain = 0; chain < 5; ++chain) {
    const int n = chainSize(chain);
    std::vector<int> fixed;
    for (int k = 0; k < n; ++k)
      if (held[static_cast<std::size_t>(chain)][static_cast<std::size_t>(k)]) fixed.push_back(k);
    double* block = st.chain(chain);
    if (static_cast<int>(fixed.size()) == n) {
      problem.SetManifold(block, nullptr);
      problem.SetParameterBlockConstant(block);
      continue;
    }
    problem.SetParameterBlockVariable(block);
    problem.SetManifold(block, fixed.empty() ? nullptr : new ceres::SubsetManifold(n, fixed));
  }
}

// Moves the rotation vector w into the anchor: R0 <- Exp(w) R0, w <- 0, and
// sets q to the result.
void foldRotation(fitting::SharedRotation& rotation, State& st) {
  const Mat3 r = fitting::rotationAt(rotation, st.w);
  rotation.setAnchor(r);
  std::fill(std::begin(st.w), std::end(st.w), 0.0);
  const Quat q(r);
  st.q[0] = q.w();
  st.q[1] = q.x();
  st.q[2] = q.y();
  st.q[3] = q.z();
}

Mat3 rotationOf(const State& st) {
  return Quat(st.q[0], st.q[1], st.q[2], st.q[3]).normalized().toRotationMatrix();
}

// Solves `problem` (whose chain blocks are st's) with the bounds handled as
// an active set (see above). `summary` is the last solve's, with the first
// solve's initial cost and the iterations of all.
void solveWithActiveBounds(ceres::Problem& problem, ceres::Solver::Options so,
                           const JointLimits& limits,
                           const std::array<const ceres::CostFunction*, 5>& chain_costs,
                           fitting::SharedRotation& rotation, State& st,
                           ceres::Solver::Summary& summary) {
  // At most this many updates of the held set; the last solve runs to
  // convergence whatever it touches (Ceres' clamping still keeps it in range).
  constexpr int kMaxRounds = 6;
  constexpr double kLaterRoundsTrustRegionRadius = 100.0;
  // EndSolveEarly reads the controls as Ceres moves them.
  so.update_state_every_iteration = true;
  HeldControls held = heldAt(limits, chain_costs, st);
  double initial_cost = 0;
  int successful = 0, unsuccessful = 0;
  for (int round = 0; round < kMaxRounds; ++round) {
    applyHeld(problem, st, held);
    const bool last = round + 1 == kMaxRounds;
    EndSolveEarly stop(limits, held, st, !last);
    so.callbacks.assign(1, &stop);
    so.max_num_iterations = std::max(1, so.max_num_iterations - successful - unsuccessful);
    // A later round starts at the previous round's solution, where the
    // model was good up to its last steps: a first radius of 100 (3x the
    // first round's) saves the steps of growing the region again.
    if (round == 1) so.initial_trust_region_radius = kLaterRoundsTrustRegionRadius;
    ceres::Solve(so, &problem, &summary);
    foldRotation(rotation, st);
    // Ceres would report "User callback returned SOLVER_TERMINATE_SUCCESSFULLY".
    if (stop.endedOnRejections())
      summary.message = std::to_string(EndSolveEarly::kMaxRejectedInARow) +
                        " steps in a row rejected: the cost is not smooth here (a kink of the "
                        "correlations); the last accepted point is kept";
    if (round == 0) initial_cost = summary.initial_cost;
    successful += summary.num_successful_steps;
    unsuccessful += summary.num_unsuccessful_steps;
    if (!summary.IsSolutionUsable()) break;
    double release_gain = 0;
    const HeldControls next = heldAt(limits, chain_costs, st, held, &release_gain);
    // A solve that converged with this held set is done unless releasing a
    // control would lower the cost by more than the solver's own tolerance.
    if (!stop.reachedBound() && release_gain <= so.function_tolerance * summary.final_cost) break;
    held = next;
  }
  summary.initial_cost = initial_cost;
  summary.num_successful_steps = successful;
  summary.num_unsuccessful_steps = unsuccessful;
}

// Builds the bounded problem for one frame and solves it from `st` (dogleg,
// the bounds as an active set), leaving the solution in `st`.
// With `alternative`, starts from whichever of `st` and it has the lower
// cost, and returns true if that was the alternative.
bool runSolver(const HandModel& model, const FitOptions& options, const Frame& f, State& st,
               ceres::Solver::Summary& summary, const State* alternative = nullptr) {
  const JointLimits& limits = model.limits();
  const bool bones = options.residual == FitResidual::BoneDirections;
  const double huber = options.huber_scale_mm;

  const double s_min = options.min_hand_length_mm / model.handLength();
  const double s_max = options.max_hand_length_mm / model.handLength();
  // Start inside the bounds (a warm start may come from other options).
  auto clampState = [&](State& x) {
    for (int chain = 0; chain < 5; ++chain)
      for (int k = 0; k < chainSize(chain); ++k)
        x.chain(chain)[k] = chainControlRange(limits, chain, k).clamp(x.chain(chain)[k]);
    x.s[0] = std::clamp(x.s[0], s_min, s_max);
    std::fill(std::begin(x.w), std::end(x.w), 0.0);  // the orientation is q
    const double norm =
        std::sqrt(x.q[0] * x.q[0] + x.q[1] * x.q[1] + x.q[2] * x.q[2] + x.q[3] * x.q[3]);
    for (double& v : x.q) v /= norm;
  };
  clampState(st);
  // The rotation is a rotation vector about an anchor, not a quaternion on
  // Ceres' QuaternionManifold: 3 Jacobian columns instead of 4 and no
  // manifold product per block, computed once per evaluation (residuals.h).
  fitting::SharedRotation rotation(rotationOf(st));
  ceres::Problem problem;
  problem.AddParameterBlock(st.w, 3);
  problem.AddParameterBlock(st.t, 3);
  problem.AddParameterBlock(st.s, 1);
  problem.SetParameterLowerBound(st.s, 0, s_min);
  problem.SetParameterUpperBound(st.s, 0, s_max);
  for (int chain = 0; chain < 5; ++chain) {
    const int n = chainSize(chain);
    problem.AddParameterBlock(st.chain(chain), n);
    for (int k = 0; k < n; ++k) {
      const RangeDeg r = chainControlRange(limits, chain, k);
      problem.SetParameterLowerBound(st.chain(chain), k, r.min);
      problem.SetParameterUpperBound(st.chain(chain), k, r.max);
    }
  }

  // Palm landmarks: positions.
  const ceres::CostFunction* palm_cost = nullptr;
  {
    const std::array<Vec3, kLandmarkCount> rest = expectedRestLandmarks(model, options);
    PalmResidual palm;
    for (std::size_t i = 0; i < kPalmLandmarks.size(); ++i) {
      const auto l = static_cast<std::size_t>(kPalmLandmarks[i]);
      palm.model_mm[i] = rest[l];
      palm.observed_mm[i] = f.w[l] > 0 ? f.obs[l] : Vec3::Zero();
      palm.sqrt_weight[i] = std::sqrt(f.w[l]);
    }
    palm.huber_scale = huber;
    palm.rotation = &rotation;
    auto* cost = new fitting::PalmCost(palm);
    palm_cost = cost;
    problem.AddResidualBlock(cost, nullptr, st.w, st.t, st.s);
  }

  // Chains: positions, or bone directions at the model's bone lengths.
  std::array<const ceres::CostFunction*, 5> chain_costs{};
  for (int chain = 0; chain < 5; ++chain) {
    const int l0 = chainFirstLandmark(chain);
    std::array<double, 3> lengths{};
    if (chain == 0) {
      const ThumbGeometry& g = model.thumb();
      lengths = {g.metacarpal_length, g.proximal_length, g.distal_length};
    } else {
      const FingerGeometry& g = model.finger(kFingers[static_cast<std::size_t>(chain - 1)]);
      lengths = {g.proximal_length, g.middle_length, g.distal_length};
    }
    std::array<Vec3, 3> target;
    target.fill(Vec3::Zero());
    std::array<double, 3> sqrt_weight{};
    for (int k = 0; k < 3; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const int l = l0 + k + 1;
      if (!bones) {
        sqrt_weight[i] = std::sqrt(f.w[static_cast<std::size_t>(l)]);
        target[i] = f.present(l) ? f.at(l) : Vec3::Zero();
        continue;
      }
      // A bone needs both ends; its weight is the smaller of the two.
      const double w =
          std::min(f.w[static_cast<std::size_t>(l)], f.w[static_cast<std::size_t>(l - 1)]);
      const Vec3 bone = w > 0 ? Vec3(f.at(l) - f.at(l - 1)) : Vec3::Zero();
      if (w > 0 && bone.norm() > 1e-6) {
        // The first bone of a chain (finger MCP→PIP, thumb CMC→MCP) weighs
        // FitOptions::proximal_bone_weight (MediaPipe's knuckle landmark).
        sqrt_weight[i] = std::sqrt(w * (k == 0 ? options.proximal_bone_weight : 1.0));
        target[i] = bone.normalized() * lengths[i];
      }
    }
    if (chain == 0) {
      ChainResidual<true> r;
      r.thumb = &model.thumb();
      r.limits = &limits;
      r.bone_directions = bones;
      r.target = target;
      r.sqrt_weight = sqrt_weight;
      r.huber_scale = huber;
      r.rotation = &rotation;
      auto* cost = new fitting::ChainCost<true>(r);
      chain_costs[0] = cost;
      problem.AddResidualBlock(cost, nullptr, st.w, st.t, st.s, st.thumb);
    } else {
      ChainResidual<false> r;
      r.finger = &model.finger(kFingers[static_cast<std::size_t>(chain - 1)]);
      r.limits = &limits;
      r.bone_directions = bones;
      r.target = target;
      r.sqrt_weight = sqrt_weight;
      r.huber_scale = huber;
      r.rotation = &rotation;
      auto* cost = new fitting::ChainCost<false>(r);
      chain_costs[static_cast<std::size_t>(chain)] = cost;
      problem.AddResidualBlock(cost, nullptr, st.w, st.t, st.s, st.chain(chain));
    }
  }

  bool took_alternative = false;
  if (alternative != nullptr) {
    // Start from the cheaper; st's arrays are the problem's parameter blocks.
    // Each cost at its own orientation (w = 0 about it).
    State alt = *alternative;
    clampState(alt);
    rotation.setAnchor(rotationOf(alt));
    const double alt_cost = costAt(palm_cost, chain_costs, alt);
    rotation.setAnchor(rotationOf(st));
    took_alternative = alt_cost < costAt(palm_cost, chain_costs, st);
    if (took_alternative) {
      st = alt;
      rotation.setAnchor(rotationOf(st));
    }
  }

  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  // Dogleg: with the bounds as an active set it costs the same as
  // Levenberg-Marquardt within 10%, a little less on warm frames, which are
  // what sequences fit (docs/fitting.md, "Solver").
  so.trust_region_strategy_type = ceres::DOGLEG;
  // The trust region in the parameters' own units, not Jacobi-scaled: the
  // first step's norm, over entries in degrees (controls), mm (translation),
  // radians (rotation) and a ratio (scale), is at most 30. In effect the
  // controls move by at most 30 degrees together and the wrist by 30 mm,
  // while the rotation and the scale, small numbers in these units, are
  // hardly held back. Scaled, the radius had to stay small (10) for the few
  // fits that a long first step sends to another minimum, and that also held
  // back the rotation, so most frames spent two steps growing the region;
  // this is 10% faster per frame. docs/fitting.md ("Solver") says what 20
  // and 40 do instead.
  so.jacobi_scaling = false;
  so.initial_trust_region_radius = 30.0;
  // 23 parameters: the dense normal equations are the cheapest exact solve.
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  // With bounds, Ceres by default line-searches along the projected step,
  // evaluating the Jacobian several times per iteration (3x the fit's cost
  // here); projecting the step onto the bounds alone converges as well.
  so.max_num_line_search_step_size_iterations = 0;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.gradient_tolerance = 1e-12;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  solveWithActiveBounds(problem, so, limits, chain_costs, rotation, st, summary);
  return took_alternative;
}

}  // namespace

HandFit Fitter::solve(const ObservedLandmarks& observed, const HandFit& start, FitStart how,
                      const HandFit* alternative) const {
  const Frame f = rightHandFrame(observed, options_.side);
  const bool left = options_.side == Side::Left;
  const JointLimits& limits = model_.limits();

  auto toState = [&](const HandFit& h) {
    return stateFrom(h.controls, left ? mirrorRotation(h.root.rotation) : h.root.rotation,
                     left ? mirrorX(h.root.translation) : h.root.translation, h.scale);
  };
  State st = toState(start);
  ceres::Solver::Summary summary;
  if (alternative != nullptr) {
    const State alt = toState(*alternative);
    if (runSolver(model_, options_, f, st, summary, &alt)) how = FitStart::ClosedFormInstead;
  } else {
    runSolver(model_, options_, f, st, summary);
  }
  int iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;

  // Finger branch check. Bend past 90 moves the PIP only once it exceeds the
  // hook (PIP = max(bend - 90, hook), §4), so with the MCP at 90 the cost is
  // flat in bend over [90, 90 + hook]: a fit that arrives there on the hook's
  // side cannot see that a larger bend (and a smaller hook) would explain a
  // PIP bent more than 1.5 × DIP. Where that is possible, restart those
  // fingers from their angles read at the fitted pose, and keep the better.
  // A finger with a missing PIP, DIP or tip cannot be read that way; it is
  // restarted on the bend's side with the same PIP (bend = 90 + hook, hook 0),
  // from where the solver moves PIP and DIP independently.
  if (summary.IsSolutionUsable()) {
    const Mat3 r = rotationOf(st);
    const HandshapeControls read =
        readControls(model_, spread_axes_, palmOffsetsMm(model_, options_), f, r,
                     Vec3(st.t[0], st.t[1], st.t[2]), st.s[0]);
    State alt = st;
    bool changed = false;
    for (std::size_t i = 0; i < 4; ++i) {
      const double bend = st.fingers[i][1], hook = st.fingers[i][2];
      const FingerControls& fr = read.fingers[i];
      const bool flat =
          bend >= limits.finger_mcp_bend.max - 1.0 && bend - limits.finger_mcp_bend.max < hook;
      if (!flat) continue;
      const int l0 = static_cast<int>(mcpLandmark(kFingers[i]));
      const bool readable = f.present(l0 + 1) && f.present(l0 + 2) && f.present(l0 + 3);
      if (!readable) {
        const Control bend_control =
            static_cast<Control>(static_cast<int>(Control::IndexBend) + 3 * static_cast<int>(i));
        alt.fingers[i][1] =
            std::min(limits.finger_mcp_bend.max + hook, controlRange(limits, bend_control).max);
        alt.fingers[i][2] = 0;
        changed = true;
      } else if (fr.bend - limits.finger_mcp_bend.max > fr.hook) {
        alt.fingers[i][1] = fr.bend;
        alt.fingers[i][2] = fr.hook;
        changed = true;
      }
    }
    if (changed) {
      ceres::Solver::Summary alt_summary;
      runSolver(model_, options_, f, alt, alt_summary);
      iterations += alt_summary.num_successful_steps + alt_summary.num_unsuccessful_steps;
      if (alt_summary.IsSolutionUsable() && alt_summary.final_cost < summary.final_cost) {
        alt_summary.initial_cost = summary.initial_cost;
        st = alt;
        summary = alt_summary;
      }
    }
  }

  HandFit fit = start;
  fit.report = FitReport{};
  FitReport& report = fit.report;
  report.message = summary.message;
  report.iterations = iterations;
  report.initial_cost = summary.initial_cost;
  report.final_cost = summary.final_cost;
  report.start = how;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      report.termination = FitTermination::Converged;
      break;
    case ceres::NO_CONVERGENCE:
      report.termination = FitTermination::NoConvergence;
      break;
    default:
      report.termination = FitTermination::Failure;
      break;
  }
  if (report.usable()) {
    fit.controls = controlsFrom(st);
    const Mat3 r = rotationOf(st);
    const Vec3 t(st.t[0], st.t[1], st.t[2]);
    fit.root = {left ? mirrorRotation(r) : r, left ? mirrorX(t) : t};
    fit.scale = st.s[0];
  }
  // The residuals are to where the fit expects each landmark: joint centre,
  // plus the tracker's offset on the palm (mirrored for a left hand).
  std::array<Vec3, kLandmarkCount> fitted = fit.landmarks(model_, options_.side);
  const std::array<Vec3, kLandmarkCount> offsets = palmOffsetsMm(model_, options_);
  for (std::size_t i = 0; i < kLandmarkCount; ++i)
    fitted[i] +=
        fit.root.rotation * (fit.scale * (left ? leftPalmFromRight(offsets[i]) : offsets[i]));
  for (std::size_t i = 0; i < kLandmarkCount; ++i)
    report.residual_mm[i] =
        observed.weights[i] > 0
            ? std::optional<double>((fitted[i] - observed.positions_mm[i]).norm())
            : std::nullopt;
  return fit;
}

namespace {

// Landmarks farther than this from the origin are not a hand's (a tracker's
// world coordinates are about the hand's centre, the model's about the
// wrist); the bound keeps squares and sums far from overflow.
constexpr double kMaxLandmarkDistanceMm = 1e5;
// A hand's palm landmarks span 60-100 mm; below this they are collapsed
// (all zero, coincident, or scaled by 1e-300) and no similarity maps the
// model's palm onto them.
constexpr double kMinPalmSpanMm = 1.0;

// Why no hand can be fitted to `o`, or nullopt. Checked before anything
// divides by the palm's size or asserts finite numbers, so that bad input
// is a report, not an abort.
std::optional<std::string> unfittable(const ObservedLandmarks& o) {
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    const std::string which = "landmark " + std::to_string(i);
    if (!std::isfinite(o.weights[i]) || o.weights[i] < 0)
      return which + ": its weight is not a finite number >= 0";
    if (o.weights[i] == 0) continue;
    if (!o.positions_mm[i].allFinite()) return which + ": not finite";
    if (o.positions_mm[i].norm() > kMaxLandmarkDistanceMm)
      return which + ": farther than 100 m from the origin";
  }
  int palm = 0;
  for (int l : kPalmLandmarks) palm += o.weights[static_cast<std::size_t>(l)] > 0 ? 1 : 0;
  if (palm < 3) return std::nullopt;  // too few to fit: reported as such by fit
  double span = 0;
  for (int a : kPalmLandmarks)
    for (int b : kPalmLandmarks) {
      const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
      if (o.weights[ia] > 0 && o.weights[ib] > 0)
        span = std::max(span, (o.positions_mm[ia] - o.positions_mm[ib]).norm());
    }
  if (span < kMinPalmSpanMm)
    return "the palm landmarks span " + std::to_string(span) +
           " mm (degenerate: coincident or collapsed points)";
  return std::nullopt;
}

// The closed-form start of nearly degenerate landmarks (collinear palm
// points) can still come out non-finite; the solver must not start there.
bool isFinite(const HandFit& h) {
  for (int i = 0; i < kControlCount; ++i)
    if (!std::isfinite(get(h.controls, static_cast<Control>(i)))) return false;
  return std::isfinite(h.scale) && h.root.rotation.allFinite() && h.root.translation.allFinite();
}

}  // namespace

HandFit Fitter::fit(const ObservedLandmarks& observed, const HandFit* warm_start) const {
  HandFit out = fitHand(observed, warm_start);
  // The arm is read after the hand's fit, against its palm frame: the elbow
  // does not constrain the hand's own landmarks (docs/fitting.md,
  // "Orientation from the arm"), so the hand's fit is the same with or
  // without it.
  out.arm.reset();
  if (observed.arm && out.report.usable())
    out.arm = fitArm(out.root, options_.side, *observed.arm, model_.limits(), options_.arm);
  return out;
}

HandFit Fitter::fitHand(const ObservedLandmarks& observed, const HandFit* warm_start) const {
  auto notFitted = [&](FitTermination why, std::string message) {
    HandFit none = warm_start != nullptr ? *warm_start : HandFit{};
    none.report = FitReport{};
    none.report.termination = why;
    none.report.message = std::move(message);
    none.report.start = warm_start != nullptr ? FitStart::Warm : FitStart::Cold;
    return none;
  };
  const int present = observed.presentCount();
  if (const std::optional<std::string> why = unfittable(observed))
    return notFitted(FitTermination::Failure, "not fitted: " + *why);
  const Frame f = rightHandFrame(observed, options_.side);
  const int palm = palmPresent(f);
  if (present < options_.min_landmarks || palm < 3)
    return notFitted(FitTermination::InsufficientLandmarks,
                     std::to_string(present) + " landmarks present (" + std::to_string(palm) +
                         " on the palm); need " + std::to_string(options_.min_landmarks) +
                         ", of which 3 on the palm");
  if (warm_start != nullptr && warm_start->report.usable()) {
    // Start from the previous frame's fit or from the closed-form guess,
    // whichever explains this frame better: the guess is cheap, and a
    // previous fit can sit on the wrong side of a correlation's kink (a bend
    // hidden by the hook, §4) that the guess reads off directly.
    const HandFit guess = coldStart(observed);
    if (!isFinite(guess))
      return notFitted(FitTermination::Failure, "not fitted: degenerate palm landmarks");
    HandFit fit = solve(observed, *warm_start, FitStart::Warm, &guess);
    if (options_.cold_restart_rms_mm <= 0 || !fit.report.usable() ||
        fit.report.start != FitStart::Warm ||
        std::sqrt(2.0 * fit.report.final_cost / present) <= options_.cold_restart_rms_mm)
      return fit;
    HandFit cold = solve(observed, guess, FitStart::ClosedFormInstead);
    if (cold.report.usable() && cold.report.final_cost < fit.report.final_cost) {
      cold.report.iterations += fit.report.iterations;
      return cold;
    }
    return fit;
  }
  const HandFit guess = coldStart(observed);
  if (!isFinite(guess))
    return notFitted(FitTermination::Failure, "not fitted: degenerate palm landmarks");
  return solve(observed, guess, FitStart::Cold);
}

std::array<Vec3, 6> measurePalmOffsets(const Fitter& fitter,
                                       std::span<const ObservedLandmarks> frames,
                                       std::span<const HandFit> fits) {
  HANDSHAPE_ASSERT(frames.size() == fits.size(), "measurePalmOffsets: one fit per frame");
  const HandModel& model = fitter.model();
  const Side side = fitter.options().side;
  const bool left = side == Side::Left;
  std::array<std::array<std::vector<double>, 3>, 6> samples;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (!fits[f].report.usable()) continue;
    const HandFit& fit = fits[f];
    HandPose pose;
    poseFromControls(model, fit.controls, pose, nullptr, {.side = side});
    for (std::size_t i = 0; i < kPalmLandmarks.size(); ++i) {
      const auto l = static_cast<std::size_t>(kPalmLandmarks[i]);
      if (!(frames[f].weights[l] > 0)) continue;
      // Observed point in the fitted palm frame, at the model's size.
      Vec3 d = fit.root.rotation.transpose() * (frames[f].positions_mm[l] - fit.root.translation) /
                   fit.scale -
               pose.landmarks[l];
      if (left) d = leftPalmFromRight(d);  // offsets are stated for the right hand
      for (int c = 0; c < 3; ++c) samples[i][static_cast<std::size_t>(c)].push_back(d[c]);
    }
  }
  std::array<Vec3, 6> out = detail::zeroPalmOffsets();
  for (std::size_t i = 0; i < out.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      std::vector<double>& v = samples[i][static_cast<std::size_t>(c)];
      if (v.empty()) continue;
      const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
      std::nth_element(v.begin(), mid, v.end());
      out[i][c] = *mid / model.handLength();
    }
  return out;
}

std::array<Vec3, 6> calibratePalmOffsets(const HandModel& model, const FitOptions& options,
                                         std::span<const ObservedLandmarks> frames, int rounds) {
  FitOptions o = options;
  for (int round = 0; round < rounds; ++round) {
    const Fitter fitter(model, o);
    const std::vector<HandFit> fits = fitSequence(fitter, frames);
    o.palm_landmark_offset_per_hl = measurePalmOffsets(fitter, frames, fits);
  }
  return o.palm_landmark_offset_per_hl;
}

FitOptions FitOptions::mediaPipe() {
  FitOptions o;
  o.residual = FitResidual::BoneDirections;
  o.proximal_bone_weight = 0.1;
  // Where MediaPipe's world landmarks put the palm against the model's joint
  // centres, per hand length, palm frame (x palmar, y radial, z distal):
  // calibratePalmOffsets (3 rounds from zero) with these options on the
  // tfjs-asl-hand recording, all 325 frames. At the default 190 mm, in mm:
  // wrist (-5.1, -4.0, -2.7), thumb CMC (4.8, 4.5, 4.1), index MCP (1.8, 3.4,
  // -0.9), middle (-4.3, 1.2, 1.4), ring (-1.0, -1.4, 3.6), pinky (3.5, -2.5,
  // -4.0): its wrist point sits toward the back of the hand and the little
  // finger, its thumb CMC in front of and radial to the joint. Measured, and
  // checked on frames not used to measure them, in docs/fitting.md, "Where
  // MediaPipe puts the palm".
  o.palm_landmark_offset_per_hl = {
      Vec3(-0.02700, -0.02106, -0.01423), Vec3(0.02505, 0.02345, 0.02158),
      Vec3(0.00950, 0.01795, -0.00489),   Vec3(-0.02281, 0.00631, 0.00745),
      Vec3(-0.00526, -0.00721, 0.01911),  Vec3(0.01832, -0.01295, -0.02084)};
  return o;
}

Side inferSide(const HandModel& model, FitOptions options,
               std::span<const ObservedLandmarks> frames, int sample_frames) {
  std::vector<std::size_t> usable;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].presentCount() >= options.min_landmarks) usable.push_back(i);
  if (usable.empty() || sample_frames < 1) return Side::Right;
  const std::size_t n = std::min(usable.size(), static_cast<std::size_t>(sample_frames));
  double cost[2] = {0, 0};
  for (const Side side : {Side::Right, Side::Left}) {
    options.side = side;
    const Fitter fitter(model, options);
    for (std::size_t k = 0; k < n; ++k) {
      const HandFit fit = fitter.fit(frames[usable[k * usable.size() / n]]);
      cost[side == Side::Right ? 0 : 1] += fit.report.usable() ? fit.report.final_cost : 1e12;
    }
  }
  return cost[1] < cost[0] ? Side::Left : Side::Right;
}

std::vector<HandFit> fitSequence(const Fitter& fitter, std::span<const ObservedLandmarks> frames,
                                 const FitProgress& progress) {
  std::vector<HandFit> fits;
  fits.reserve(frames.size());
  const HandFit* last_usable = nullptr;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    fits.push_back(fitter.fit(frames[i], last_usable));
    // A frame that could not be fitted breaks the warm-start chain, so the
    // next frame starts cold rather than from a pose seen long ago.
    last_usable = fits.back().report.usable() ? &fits.back() : nullptr;
    if (progress) progress(i + 1, frames.size());
  }
  return fits;
}

}  // namespace handshape
