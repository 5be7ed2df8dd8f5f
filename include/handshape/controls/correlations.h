#pragma once
// The numbers of the rotational correlations (McDonald et al. §3.1–§3.3; the
// table "Controls and correlations" of docs/model.md), stated once for every
// implementation of the controls → joint angles map: jointAngles
// (src/controls/controls.cpp), the float batch (src/kinematics/landmarks_batch.cpp)
// and the fitter's templated chains (handshape/fitting/templated_kinematics.h).
// The ranges they scale (spread limits, the ±10° twist, the 45° opposition
// twist) are joint limits (handshape/model/joint_limits.h).

#include "handshape/model/joint_limits.h"

namespace handshape {

/// §3.3 [Rijpk91]: in hooking actions the DIP bends about 2/3 as far as the
/// PIP (dimensionless, degrees of DIP per degree of hook).
inline constexpr double kDipPerPip = 2.0 / 3.0;

/// §3.2: the opposition twist "begins when the thumb is spread by
/// approximately 60% of its range" (a fraction of the thumb spread range φ).
inline constexpr double kThumbTwistOnsetFraction = 0.6;

/// §3.2: the opposition twist is scaled down "where the bend angle θ of the
/// thumb is less than about 20°" (degrees). The scale is the linear ramp
/// clamp(θ / 20°, 0, 1) (docs/model.md, "Controls and correlations"); its kink
/// at 20° is harmless for posing.
inline constexpr double kThumbTwistFullBendDeg = 20.0;

/// §3.1: the spread-tied twist, degrees of MCP twist per degree of spread on
/// each side of 0, so that the twist is 0 at spread 0 and
/// ±finger_spread_twist_max at each spread limit.
struct SpreadTwistRates {
  double positive;  ///< for spread >= 0: twist_max / spread.max
  double negative;  ///< for spread < 0: twist_max / -spread.min
};
inline SpreadTwistRates spreadTwistRates(const JointLimits& limits) {
  return {limits.finger_spread_twist_max / limits.finger_mcp_spread.max,
          limits.finger_spread_twist_max / -limits.finger_mcp_spread.min};
}

/// §3.2: the thumb spread φ (degrees) at which the opposition twist begins,
/// 60% of the way through the spread range (58° for the default 10..90°).
inline double thumbTwistOnsetDeg(const JointLimits& limits) {
  const RangeDeg& phi = limits.thumb_cmc_spread;
  return phi.min + kThumbTwistOnsetFraction * phi.span();
}

}  // namespace handshape
