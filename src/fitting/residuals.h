#pragma once
// The residual blocks of the landmark fit (private to src/fitting).
//
// Parameter blocks (all shared by every residual block):
//   rotation    [x, y, z] rotation vector w (radians, world frame) applied to a
//               fixed anchor: world from palm R = Exp(w) · R0 (SharedRotation)
//   translation [x, y, z] mm, world position of the palm origin (the wrist landmark)
//   scale       [s] fitted hand length / the model's hand length
//   thumb       [spread, bend, mcp, ip] degrees
//   finger i    [spread, bend, hook] degrees
// One block holds the six palm landmarks (they depend on the pose only), and
// one block per chain holds its three moving landmarks, so each block
// differentiates only the parameters it depends on.
//
// Robust loss. Each landmark's residual vector r (mm) is replaced by
//   r' = sqrt(w) · g(|r|²) · r,   g(s)² = huber(s) / s,
// where huber(s) = s for s <= a² and 2a·sqrt(s) - a² beyond, so that
// |r'|² = w · huber(|r|²): the per-landmark Huber cost. Ceres' LossFunction
// would apply to a whole block (here a chain of three landmarks) instead of
// each landmark; folding the loss into the residual keeps it per landmark
// with one block per chain. g = 1 inside the quadratic zone, so the residual
// is smooth there, and the Jacobian of the transformed residual keeps full
// rank (its radial factor is 1 / (2 - a/|r|) in (1/2, 1]).

#include "handshape/fitting/templated_kinematics.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <ceres/jet.h>
#include <ceres/rotation.h>
#include <ceres/sized_cost_function.h>
#include <cmath>
#include <limits>

namespace handshape::fitting {

/// Applies sqrt(weight) and the per-landmark Huber factor to r in place.
template <class T>
void robustify(Vec3T<T>& r, double sqrt_weight, double huber_scale) {
  using std::sqrt;
  if (huber_scale > 0) {
    const T s = r.squaredNorm();
    const double a2 = huber_scale * huber_scale;
    if (s > T(a2)) r *= sqrt((T(2.0 * huber_scale) * sqrt(s) - T(a2)) / s);
  }
  r *= T(sqrt_weight);
}

/// Exp(w) for a rotation vector w (radians): Rodrigues' formula, with
/// Ceres' first-order form near w = 0, which is exact to first order and so
/// differentiates correctly there.
template <class T>
Mat3T<T> rotationFromVector(const T* w) {
  T m[9];
  ceres::AngleAxisToRotationMatrix(w, ceres::RowMajorAdapter3x3(m));
  Mat3T<T> r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

/// R(w) = Exp(w) · R0 and dR/dw_k, k = x, y, z.
struct RotationWithDerivatives {
  Mat3 r;
  std::array<Mat3, 3> d;
};

/// The rotation of one problem, shared by all its residual blocks: the
/// anchor R0, and R(w) with its derivatives for the last w asked for. Ceres
/// evaluates the six blocks one after another at the same parameters, so
/// this computes the rotation once per evaluation rather than once per
/// block. Not thread-safe: one per problem, evaluated on one thread
/// (Solver::Options::num_threads = 1).
class SharedRotation {
 public:
  explicit SharedRotation(const Mat3& anchor = Mat3::Identity()) { setAnchor(anchor); }

  const Mat3& anchor() const { return anchor_; }
  /// Re-anchors (the fitter folds w into R0 between solves, so w stays small).
  void setAnchor(const Mat3& anchor) {
    anchor_ = anchor;
    w_.fill(std::numeric_limits<double>::quiet_NaN());  // no w equals NaN
  }

  /// R(w) and its derivatives.
  const RotationWithDerivatives& at(const double* w) const {
    if (w[0] != w_[0] || w[1] != w_[1] || w[2] != w_[2]) {
      using J3 = ceres::Jet<double, 3>;
      const J3 wj[3] = {J3(w[0], 0), J3(w[1], 1), J3(w[2], 2)};
      const Mat3T<J3> ej = rotationFromVector(wj);
      Mat3 e;
      std::array<Mat3, 3> de;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          e(i, j) = ej(i, j).a;
          for (std::size_t k = 0; k < 3; ++k) de[k](i, j) = ej(i, j).v[static_cast<int>(k)];
        }
      value_.r = e * anchor_;
      for (std::size_t k = 0; k < 3; ++k) value_.d[k] = de[k] * anchor_;
      w_ = {w[0], w[1], w[2]};
    }
    return value_;
  }

 private:
  Mat3 anchor_;
  mutable std::array<double, 3> w_{};
  mutable RotationWithDerivatives value_;
};

/// R(w) = Exp(w) · R0 for any scalar (the functors below, for autodiff).
template <class T>
Mat3T<T> rotationAt(const SharedRotation& rotation, const T* w) {
  return rotationFromVector(w) * rotation.anchor().cast<T>();
}

/// The six palm landmarks: wrist, thumb CMC, four MCPs. Their model
/// positions do not depend on the controls.
struct PalmResidual {
  static constexpr int kCount = 6;
  static constexpr std::array<int, kCount> kLandmarks = {0, 1, 5, 9, 13, 17};

  std::array<Vec3, kCount> model_mm;     ///< model positions, palm frame, scale 1
  std::array<Vec3, kCount> observed_mm;  ///< world
  std::array<double, kCount> sqrt_weight;
  double huber_scale = 0;
  const SharedRotation* rotation = nullptr;  ///< the problem's; not owned

  template <class T>
  bool operator()(const T* w, const T* t, const T* s, T* residuals) const {
    const Mat3T<T> rot = rotationAt(*rotation, w);
    const Vec3T<T> trans(t[0], t[1], t[2]);
    for (int i = 0; i < kCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      Vec3T<T> r = rot * (s[0] * model_mm[k].cast<T>()) + trans - observed_mm[k].cast<T>();
      robustify(r, sqrt_weight[k], huber_scale);
      for (int c = 0; c < 3; ++c) residuals[3 * i + c] = r[c];
    }
    return true;
  }
};

/// The three moving landmarks of one chain (thumb MCP, IP, tip or finger PIP,
/// DIP, tip). `kThumb` selects the chain's kinematics; `kControls` is its
/// number of controls (4 thumb, 3 finger).
template <bool kThumb>
struct ChainResidual {
  static constexpr int kControls = kThumb ? 4 : 3;

  const FingerGeometry* finger = nullptr;  ///< when !kThumb
  const ThumbGeometry* thumb = nullptr;    ///< when kThumb
  const JointLimits* limits = nullptr;
  /// Positions: false. BoneDirections: true, and each target is the observed
  /// bone's unit direction times the model's bone length (mm at scale 1).
  bool bone_directions = false;
  std::array<Vec3, 3> target;  ///< set by the fitter
  std::array<double, 3> sqrt_weight{};
  double huber_scale = 0;
  const SharedRotation* rotation = nullptr;  ///< the problem's; not owned

  template <class T>
  bool operator()(const T* w, const T* t, const T* s, const T* controls, T* residuals) const {
    return residualsWith(rotationAt(*rotation, w), t, s, controls, residuals);
  }

  /// The residuals given the rotation (ChainCost passes the shared one).
  template <class T>
  bool residualsWith(const Mat3T<T>& rot, const T* t, const T* s, const T* controls,
                     T* residuals) const {
    ChainLandmarks<T> chain;
    if constexpr (kThumb)
      thumbChainLandmarks(*thumb, *limits, controls, chain);
    else
      fingerChainLandmarks(*finger, *limits, controls, chain);
    const Vec3T<T> trans(t[0], t[1], t[2]);
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      Vec3T<T> r;
      if (bone_directions)
        r = s[0] * (rot * (chain[k + 1] - chain[k]) - target[k].cast<T>());
      else
        r = rot * (s[0] * chain[k + 1]) + trans - target[k].cast<T>();
      robustify(r, sqrt_weight[k], huber_scale);
      for (int c = 0; c < 3; ++c) residuals[3 * i + c] = r[c];
    }
    return true;
  }
};

// ---------------------------------------------------------------------------
// The same residuals with hand-assembled Jacobians, which the fitter uses.
//
// Differentiating the functors above with 10- or 11-wide Jets costs most of a
// fit's time, because every operation of the chain carries the rigid pose's
// 7 derivatives. Here a finger's landmarks are differentiated in closed form
// (fingerChainLandmarksWithDerivatives), the thumb's by 4-wide Jets (its own
// controls), the rotation by 3-wide Jets once per evaluation
// (SharedRotation), and the rest is the chain rule written out:
//   e      = R (s p) + t - o                  (positions)
//   e      = s (R (p_k+1 - p_k) - target)      (bone directions)
//   r      = sqrt(w) g(|e|²) e
//   dr/dx  = sqrt(w) (g I + 2 g'(|e|²) e eᵀ) de/dx.
// tests/unit/fitting/jacobian_test.cpp checks these Jacobians against the
// functors' autodiff ones and against finite differences.

/// fingerChainLandmarks in doubles, with its derivatives:
/// d[k](:, j) = ∂out[k] / ∂controls_deg[j], mm per degree (d[0] = 0).
///
/// The ChainCost of a finger uses this instead of differentiating the whole
/// chain with 3-wide Jets, whose arithmetic GCC compiles to out-of-line calls
/// (8% of a fit's time). Only the five angles go through Jets (fingerAngles,
/// so the correlations and their branches are stated once); the chain is
/// differentiated in closed form. The bones lie in the bend plane of
/// Q = R_x(a) R_z(b): bone i is L_i u_i with u_i = R_i e_z,
/// R_i = Q R_y(β_i), β_1 = mcp, β_2 = β_1 + pip, β_3 = β_2 + dip, and
/// ∂u_i/∂β_i = R_i e_x. With V_k = out[k] - out[0]:
///   ∂out[k]/∂a = e_x × V_k,   ∂out[k]/∂b = (R_x(a) e_z) × V_k,
///   ∂out[k]/∂mcp = Σ_{i<=k} L_i R_i e_x,  ∂out[k]/∂pip = Σ_{2<=i<=k} L_i R_i e_x,
///   ∂out[k]/∂dip = [k = 3] L_3 R_3 e_x.
/// templated_kinematics_test checks it against the Jets.
inline void fingerChainLandmarksWithDerivatives(const FingerGeometry& g, const JointLimits& limits,
                                                const double* controls_deg,
                                                ChainLandmarks<double>& out,
                                                std::array<Mat3, 4>& d) {
  using J3 = ceres::Jet<double, 3>;
  const J3 controls[3] = {J3(controls_deg[0], 0), J3(controls_deg[1], 1), J3(controls_deg[2], 2)};
  const std::array<J3, 5> angles = fingerAngles(g, limits, controls);
  std::array<double, 5> values, sn, cs;
  for (std::size_t i = 0; i < 5; ++i) values[i] = angles[i].a;
  sinCos(values, sn, cs);
  std::array<Vec3, 3> across;  // R_i e_x
  fingerChainFromAngles(g, sn, cs, out, &across);

  const Vec3 z_after_x(0.0, -sn[0], cs[0]);  // R_x(a) e_z
  const std::array<double, 3> lengths = {g.proximal_length, g.middle_length, g.distal_length};
  // The angles' slopes, radians per degree of each control (rows: controls).
  auto slope = [&](std::size_t angle) -> Eigen::RowVector3d { return angles[angle].v.transpose(); };
  d[0].setZero();
  Vec3 d_mcp = Vec3::Zero(), d_pip = Vec3::Zero();
  for (std::size_t k = 1; k <= 3; ++k) {
    const Vec3 v = out[k] - out[0];
    const Vec3 bone_across = lengths[k - 1] * across[k - 1];
    d_mcp += bone_across;
    if (k >= 2) d_pip += bone_across;
    d[k] = Vec3::UnitX().cross(v) * slope(0) + z_after_x.cross(v) * slope(1) + d_mcp * slope(2) +
           d_pip * slope(3);
    if (k == 3) d[k] += bone_across * slope(4);
  }
}

/// Applies weight and Huber factor to e and, if `jac` is given, to its
/// Jacobian (3 × cols, row-major, `cols` columns) in place.
inline void robustifyWithJacobian(Vec3& e, double* jac, int cols, double sqrt_weight,
                                  double huber_scale) {
  double g = 1.0, two_gprime = 0.0;
  const double s = e.squaredNorm();
  if (huber_scale > 0 && s > huber_scale * huber_scale) {
    const double a = huber_scale, root = std::sqrt(s);
    const double h = (2.0 * a * root - a * a) / s;  // g²
    g = std::sqrt(h);
    const double dh = -a / (s * root) + a * a / (s * s);  // d(g²)/ds
    two_gprime = dh / g;                                  // 2 g'(s)
  }
  if (jac != nullptr) {
    for (int c = 0; c < cols; ++c) {
      const double de0 = jac[c], de1 = jac[cols + c], de2 = jac[2 * cols + c];
      const double proj = two_gprime * (e[0] * de0 + e[1] * de1 + e[2] * de2);
      jac[c] = sqrt_weight * (g * de0 + proj * e[0]);
      jac[cols + c] = sqrt_weight * (g * de1 + proj * e[1]);
      jac[2 * cols + c] = sqrt_weight * (g * de2 + proj * e[2]);
    }
  }
  e *= sqrt_weight * g;
}

/// PalmResidual with hand-assembled Jacobians.
class PalmCost : public ceres::SizedCostFunction<18, 3, 3, 1> {
 public:
  explicit PalmCost(const PalmResidual& data) : data_(data) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const RotationWithDerivatives& rot = data_.rotation->at(params[0]);
    const Vec3 t(params[1][0], params[1][1], params[1][2]);
    const double s = params[2][0];
    const bool want = jacobians != nullptr;
    for (int i = 0; i < PalmResidual::kCount; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Vec3& p = data_.model_mm[k];
      const Vec3 rp = rot.r * p;
      Vec3 e = s * rp + t - data_.observed_mm[k];
      // One 3 × 7 row block: [w (3) | t (3) | s (1)].
      double jac[3 * 7];
      if (want) {
        for (int c = 0; c < 3; ++c) {
          const Vec3 dw = s * (rot.d[static_cast<std::size_t>(c)] * p);
          for (int row = 0; row < 3; ++row) jac[row * 7 + c] = dw[row];
        }
        for (int row = 0; row < 3; ++row) {
          for (int c = 0; c < 3; ++c) jac[row * 7 + 3 + c] = row == c ? 1.0 : 0.0;
          jac[row * 7 + 6] = rp[row];
        }
      }
      robustifyWithJacobian(e, want ? jac : nullptr, 7, data_.sqrt_weight[k], data_.huber_scale);
      for (int row = 0; row < 3; ++row) residuals[3 * i + row] = e[row];
      if (!want) continue;
      for (int row = 0; row < 3; ++row) {
        const int r = 3 * i + row;
        if (jacobians[0] != nullptr)
          for (int c = 0; c < 3; ++c) jacobians[0][r * 3 + c] = jac[row * 7 + c];
        if (jacobians[1] != nullptr)
          for (int c = 0; c < 3; ++c) jacobians[1][r * 3 + c] = jac[row * 7 + 3 + c];
        if (jacobians[2] != nullptr) jacobians[2][r] = jac[row * 7 + 6];
      }
    }
    return true;
  }

 private:
  PalmResidual data_;
};

/// ChainResidual with hand-assembled Jacobians.
template <bool kThumb>
class ChainCost : public ceres::SizedCostFunction<9, 3, 3, 1, ChainResidual<kThumb>::kControls> {
 public:
  static constexpr int kN = ChainResidual<kThumb>::kControls;
  explicit ChainCost(const ChainResidual<kThumb>& data) : data_(data) {}

  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    const RotationWithDerivatives& rot = data_.rotation->at(params[0]);
    // Residuals alone (the solver's cost of a candidate step): the functor
    // in plain doubles, without the Jets.
    if (jacobians == nullptr)
      return data_.residualsWith(rot.r, params[1], params[2], params[3], residuals);
    const Vec3 t(params[1][0], params[1][1], params[1][2]);
    const double s = params[2][0];
    const bool want = true;
    // The chain's landmarks and their derivatives in the controls: the
    // finger's written out, the thumb's by 4-wide Jets.
    ChainLandmarks<double> chain;
    std::array<Eigen::Matrix<double, 3, kN>, 4> d_chain;
    if constexpr (kThumb) {
      using JN = ceres::Jet<double, kN>;
      std::array<JN, static_cast<std::size_t>(kN)> controls;
      for (int i = 0; i < kN; ++i) controls[static_cast<std::size_t>(i)] = JN(params[3][i], i);
      ChainLandmarks<JN> jets;
      thumbChainLandmarks(*data_.thumb, *data_.limits, controls.data(), jets);
      for (std::size_t k = 0; k < 4; ++k)
        for (int row = 0; row < 3; ++row) {
          chain[k][row] = jets[k][row].a;
          for (int c = 0; c < kN; ++c) d_chain[k](row, c) = jets[k][row].v[c];
        }
    } else {
      fingerChainLandmarksWithDerivatives(*data_.finger, *data_.limits, params[3], chain, d_chain);
    }
    constexpr int kCols = 7 + kN;  // [w (3) | t (3) | s (1) | controls (kN)]
    for (int i = 0; i < 3; ++i) {
      const auto k = static_cast<std::size_t>(i);
      // p (the landmark, or the bone ending at it) and dp/dcontrols.
      const Vec3 p = data_.bone_directions ? Vec3(chain[k + 1] - chain[k]) : chain[k + 1];
      const Eigen::Matrix<double, 3, kN> dp =
          data_.bone_directions ? Eigen::Matrix<double, 3, kN>(d_chain[k + 1] - d_chain[k])
                                : d_chain[k + 1];
      const Vec3 rp = rot.r * p;
      Vec3 e;
      double jac[3 * static_cast<std::size_t>(kCols)];
      if (data_.bone_directions)
        e = s * (rp - data_.target[k]);
      else
        e = s * rp + t - data_.target[k];
      if (want) {
        for (int c = 0; c < 3; ++c) {
          const Vec3 dw = s * (rot.d[static_cast<std::size_t>(c)] * p);
          for (int row = 0; row < 3; ++row) jac[row * kCols + c] = dw[row];
        }
        const Vec3 ds = data_.bone_directions ? Vec3(rp - data_.target[k]) : rp;
        const Eigen::Matrix<double, 3, kN> dc = s * (rot.r * dp);
        for (int row = 0; row < 3; ++row) {
          for (int c = 0; c < 3; ++c)
            jac[row * kCols + 3 + c] = !data_.bone_directions && row == c ? 1.0 : 0.0;
          jac[row * kCols + 6] = ds[row];
          for (int c = 0; c < kN; ++c) jac[row * kCols + 7 + c] = dc(row, c);
        }
      }
      robustifyWithJacobian(e, want ? jac : nullptr, kCols, data_.sqrt_weight[k],
                            data_.huber_scale);
      for (int row = 0; row < 3; ++row) residuals[3 * i + row] = e[row];
      if (!want) continue;
      for (int row = 0; row < 3; ++row) {
        const int r = 3 * i + row;
        if (jacobians[0] != nullptr)
          for (int c = 0; c < 3; ++c) jacobians[0][r * 3 + c] = jac[row * kCols + c];
        if (jacobians[1] != nullptr)
          for (int c = 0; c < 3; ++c) jacobians[1][r * 3 + c] = jac[row * kCols + 3 + c];
        if (jacobians[2] != nullptr) jacobians[2][r] = jac[row * kCols + 6];
        if (jacobians[3] != nullptr)
          for (int c = 0; c < kN; ++c) jacobians[3][r * kN + c] = jac[row * kCols + 7 + c];
      }
    }
    return true;
  }

 private:
  ChainResidual<kThumb> data_;
};

}  // namespace handshape::fitting
