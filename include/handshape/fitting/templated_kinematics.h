#pragma once
// Controls → landmarks, templated on the scalar so that Ceres can
// differentiate it automatically (T = double or ceres::Jet).
//
// This is the same maths as src/controls/controls.cpp (the correlations of
// §3.1-§4) followed by src/kinematics/forward_kinematics.cpp (the chains of
// §3), restated per chain so that a residual only pays for the chain it
// needs. tests/unit/fitting/templated_kinematics_test.cpp checks that, with
// T = double, every landmark matches forwardKinematics() to 1e-9 mm for random
// controls; change both files together.
//
// Controls are clamped to their ranges exactly as jointAngles() clamps them,
// but silently: the fitter keeps them inside the ranges with bounds, so the
// clamps only guard the evaluation. The clamps and max() make the maps
// piecewise smooth; at a kink the derivative of the branch taken is used.

#include "handshape/controls/controls.h"
#include "handshape/controls/correlations.h"
#include "handshape/core/math.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <type_traits>

namespace handshape::fitting {

template <class T>
using Vec3T = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3T = Eigen::Matrix<T, 3, 3>;

/// The four landmarks of one chain, palm frame, mm. Fingers: MCP, PIP, DIP,
/// tip. Thumb: CMC, MCP, IP, tip (MediaPipe order within the chain).
template <class T>
using ChainLandmarks = std::array<Vec3T<T>, 4>;

namespace detail {

template <class T>
T clampT(const T& v, double lo, double hi) {
  if (v < T(lo)) return T(lo);
  if (v > T(hi)) return T(hi);
  return v;
}

template <class T>
T maxT(const T& a, const T& b) {
  return a < b ? b : a;
}

// The sines and cosines of a chain's angles in one call to sinCos() (the
// kernel forwardKinematics uses; glibc's sincos per angle took 5% of a fit),
// for doubles or Ceres Jets (members a and v), which get the chain rule:
// sin' = cos, cos' = -sin.
template <class T, std::size_t N>
void sinCosAll(const std::array<T, N>& x, std::array<T, N>& s, std::array<T, N>& c) {
  std::array<double, N> xv, sv, cv;
  for (std::size_t i = 0; i < N; ++i) {
    if constexpr (std::is_same_v<T, double>)
      xv[i] = x[i];
    else
      xv[i] = x[i].a;
  }
  sinCos(xv, sv, cv);
  for (std::size_t i = 0; i < N; ++i) {
    if constexpr (std::is_same_v<T, double>) {
      s[i] = sv[i];
      c[i] = cv[i];
    } else {
      s[i] = T(sv[i], cv[i] * x[i].v);
      c[i] = T(cv[i], -sv[i] * x[i].v);
    }
  }
}

// R_x(a) · R_z(b) · R_y(c) in closed form from the angles' sines and cosines
// (forward_kinematics.cpp: rotationXZY).
template <class T>
Mat3T<T> rotationXZY(const T& sa, const T& ca, const T& sb, const T& cb, const T& sc, const T& cc) {
  Mat3T<T> r;
  r << cb * cc, -sb, cb * sc,                                   //
      ca * sb * cc + sa * sc, ca * cb, ca * sb * sc - sa * cc,  //
      sa * sb * cc - ca * sc, sa * cb, sa * sb * sc + ca * cc;
  return r;
}

// R_x(a) · R_z(b) · R_y(c) from the angles.
template <class T>
Mat3T<T> rotationXZY(const T& a, const T& b, const T& c) {
  std::array<T, 3> s, co;
  sinCosAll(std::array<T, 3>{a, b, c}, s, co);
  return rotationXZY(s[0], co[0], s[1], co[1], s[2], co[2]);
}

// R_z(a) · R_x(b) · R_z(c) in closed form from the angles' sines and cosines
// (forward_kinematics.cpp: rotationZXZ).
template <class T>
Mat3T<T> rotationZXZ(const T& sa, const T& ca, const T& sb, const T& cb, const T& sc, const T& cc) {
  Mat3T<T> r;
  r << ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc, sa * sb,  //
      sa * cc + ca * cb * sc, -sa * sc + ca * cb * cc, -ca * sb,  //
      sb * sc, sb * cc, cb;
  return r;
}

// R_z(a) · R_x(b) · R_z(c) from the angles.
template <class T>
Mat3T<T> rotationZXZ(const T& a, const T& b, const T& c) {
  std::array<T, 3> s, co;
  sinCosAll(std::array<T, 3>{a, b, c}, s, co);
  return rotationZXZ(s[0], co[0], s[1], co[1], s[2], co[2]);
}

// R · R_y(angle) given the angle's sine s and cosine c, touching only the
// two columns that change.
template <class T>
void postRotateY(Mat3T<T>& r, const T& s, const T& c) {
  const Vec3T<T> x = r.col(0), z = r.col(2);
  r.col(0) = c * x - s * z;
  r.col(2) = s * x + c * z;
}

}  // namespace detail

/// A finger's five chain angles (radians) from its controls (degrees):
/// a = radiation + spread and b = convergence twist + spread-tied twist (the
/// bend plane's orientation, R_x(a) R_z(b)), then the MCP, PIP and DIP
/// flexions. These are controls.cpp fingerJoints()'s correlations.
template <class T>
std::array<T, 5> fingerAngles(const FingerGeometry& g, const JointLimits& limits,
                              const T* controls_deg) {
  const T spread =
      detail::clampT(controls_deg[0], limits.finger_mcp_spread.min, limits.finger_mcp_spread.max);
  const T bend = detail::clampT(controls_deg[1], limits.finger_mcp_bend.min,
                                limits.finger_mcp_bend.max + limits.finger_pip.max);
  const T hook = detail::clampT(controls_deg[2], 0.0, limits.finger_pip.max);
  // controls.cpp, fingerJoints(): spread-tied twist, bend = MCP then PIP,
  // hook = PIP with DIP = 2/3 PIP, PIP = max of the two.
  const SpreadTwistRates rates = spreadTwistRates(limits);
  const double per_degree = spread >= T(0.0) ? rates.positive : rates.negative;
  const T twist = spread * per_degree;
  const T mcp_bend = detail::clampT(bend, limits.finger_mcp_bend.min, limits.finger_mcp_bend.max);
  const T pip_from_bend =
      detail::clampT(T(bend - limits.finger_mcp_bend.max), 0.0, limits.finger_pip.max);
  const T pip = detail::maxT(pip_from_bend, hook);
  const T dip = detail::clampT(T(hook * kDipPerPip), limits.finger_dip.min, limits.finger_dip.max);
  return {T(g.radiation) + spread * kDegToRad, T(g.convergence_twist) + twist * kDegToRad,
          mcp_bend * kDegToRad, T(pip * kDegToRad), T(dip * kDegToRad)};
}

/// One finger's landmarks (MCP, PIP, DIP, tip) in the palm frame of a right
/// hand, mm, from its fingerAngles(), with their sines and cosines. With
/// `across`, also each bone's frame x axis R_i e_x (bone i points along
/// R_i e_z), which the fitter's closed-form derivatives need.
template <class T>
void fingerChainFromAngles(const FingerGeometry& g, const std::array<T, 5>& s,
                           const std::array<T, 5>& c, ChainLandmarks<T>& out,
                           std::array<Vec3T<T>, 3>* across = nullptr) {
  Mat3T<T> r = detail::rotationXZY(s[0], c[0], s[1], c[1], s[2], c[2]);
  out[0] = g.mcp_position.cast<T>();
  out[1] = out[0] + T(g.proximal_length) * r.col(2);
  if (across != nullptr) (*across)[0] = r.col(0);
  detail::postRotateY(r, s[3], c[3]);
  out[2] = out[1] + T(g.middle_length) * r.col(2);
  if (across != nullptr) (*across)[1] = r.col(0);
  detail::postRotateY(r, s[4], c[4]);
  out[3] = out[2] + T(g.distal_length) * r.col(2);
  if (across != nullptr) (*across)[2] = r.col(0);
}

/// One finger's landmarks (MCP, PIP, DIP, tip) in the palm frame of a right
/// hand, mm. `controls_deg` = {spread, bend, hook}, degrees.
template <class T>
void fingerChainLandmarks(const FingerGeometry& g, const JointLimits& limits, const T* controls_deg,
                          ChainLandmarks<T>& out) {
  std::array<T, 5> s, c;
  detail::sinCosAll(fingerAngles(g, limits, controls_deg), s, c);
  fingerChainFromAngles(g, s, c, out);
}

/// The thumb's landmarks (CMC, MCP, IP, tip) in the palm frame of a right
/// hand, mm. `controls_deg` = {spread, bend, mcp, ip}, degrees.
template <class T>
void thumbChainLandmarks(const ThumbGeometry& g, const JointLimits& limits, const T* controls_deg,
                         ChainLandmarks<T>& out) {
  const RangeDeg& phi = limits.thumb_cmc_spread;
  const T spread = detail::clampT(controls_deg[0], phi.min, phi.max);
  const T bend =
      detail::clampT(controls_deg[1], limits.thumb_cmc_bend.min, limits.thumb_cmc_bend.max);
  const T mcp = detail::clampT(controls_deg[2], limits.thumb_mcp.min, limits.thumb_mcp.max);
  const T ip = detail::clampT(controls_deg[3], limits.thumb_ip.min, limits.thumb_ip.max);
  // controls.cpp, thumbJoints(): the opposition twist (§3.2).
  const double onset = thumbTwistOnsetDeg(limits);
  const T spread_factor = detail::clampT(T((spread - onset) / (phi.max - onset)), 0.0, 1.0);
  const T bend_factor = detail::clampT(T(bend / kThumbTwistFullBendDeg), 0.0, 1.0);
  const T twist =
      limits.thumb_cmc_twist.min + limits.thumb_cmc_twist.span() * spread_factor * bend_factor;

  std::array<T, 5> s, c;
  detail::sinCosAll(
      std::array<T, 5>{T(-bend * kDegToRad), T(-spread * kDegToRad),
                       T(g.rest_twist) + twist * kDegToRad, T(mcp * kDegToRad), T(ip * kDegToRad)},
      s, c);
  Mat3T<T> r = detail::rotationZXZ(s[0], c[0], s[1], c[1], s[2], c[2]);
  out[0] = g.cmc_position.cast<T>();
  out[1] = out[0] + T(g.metacarpal_length) * r.col(2);
  detail::postRotateY(r, s[3], c[3]);
  out[2] = out[1] + T(g.proximal_length) * r.col(2);
  detail::postRotateY(r, s[4], c[4]);
  out[3] = out[2] + T(g.distal_length) * r.col(2);
}

}  // namespace handshape::fitting
