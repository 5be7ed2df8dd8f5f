#pragma once
// The residual blocks of the landmark fit (private to src/fitting).
//
// Parameter blocks (all shared by every residual block):
//   rotation    [w, x, y, z] unit quaternion, world from palm (QuaternionManifold)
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
#include <cmath>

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

template <class T>
Mat3T<T> rotationFromQuaternion(const T* q_wxyz) {
  T m[9];
  ceres::QuaternionToRotation(q_wxyz, m);  // row-major, normalises q
  Mat3T<T> r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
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

  template <class T>
  bool operator()(const T* q, const T* t, const T* s, T* residuals) const {
    const Mat3T<T> rot = rotationFromQuaternion(q);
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

  template <class T>
  bool operator()(const T* q, const T* t, const T* s, const T* controls, T* residuals) const {
    ChainLandmarks<T> chain;
    if constexpr (kThumb)
      thumbChainLandmarks(*thumb, *limits, controls, chain);
    else
      fingerChainLandmarks(*finger, *limits, controls, chain);
    const Mat3T<T> rot = rotationFromQuaternion(q);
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

}  // namespace handshape::fitting
