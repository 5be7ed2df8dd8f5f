#pragma once
// The 16 handshape controls of §4 and the joint angles they produce (§3.3).
// Controls are what a person sets (degrees); JointAngles are what the
// kinematics consumes (radians, every correlation applied).

#include "handshape/model/digits.h"
#include "handshape/model/hand_model.h"

#include <array>
#include <string_view>

namespace handshape {

/// One finger's controls, degrees (§4).
struct FingerControls {
  double spread = 0;  ///< MCP about the radiated x, + toward the pinky side; [-25, 30]
  double bend = 0;    ///< MCP first (to 90), then the PIP alone; [-15, 90 + PIP max]
  double hook = 0;    ///< PIP = hook, DIP = 2/3 hook; [0, PIP max]
  bool operator==(const FingerControls&) const = default;
};

/// The thumb's controls, degrees (§3.2, §4).
struct ThumbControls {
  double spread = 10;  ///< φ, CMC away from the palm z; [10, 90]
  double bend = 0;     ///< θ, CMC about the palm z, 0 in the palm plane; [-25, 120]
  double mcp = 0;      ///< MCP hinge; [-10, 55]
  double ip = 0;       ///< IP hinge (the paper's "DIP Bend"); [-15, 80]
  bool operator==(const ThumbControls&) const = default;
};

/// A handshape: the 16 control values. Default-constructed = the neutral hand
/// (fingers straight and together, thumb at minimum spread in the palm plane).
struct HandshapeControls {
  ThumbControls thumb;
  std::array<FingerControls, kFingerCount> fingers{};
  FingerControls& finger(Finger f) { return fingers[index(f)]; }
  const FingerControls& finger(Finger f) const { return fingers[index(f)]; }
  bool operator==(const HandshapeControls&) const = default;
};

/// Identifies one of the 16 controls; names are "thumb.spread", "index.hook", ...
enum class Control : int {
  ThumbSpread = 0,
  ThumbBend,
  ThumbMcp,
  ThumbIp,
  IndexSpread,
  IndexBend,
  IndexHook,
  MiddleSpread,
  MiddleBend,
  MiddleHook,
  RingSpread,
  RingBend,
  RingHook,
  PinkySpread,
  PinkyBend,
  PinkyHook,
};
inline constexpr int kControlCount = 16;
std::string_view name(Control c);
/// The control's range, degrees, derived from the model's joint limits.
RangeDeg controlRange(const JointLimits& limits, Control c);
/// Read or write one control by id.
double get(const HandshapeControls& controls, Control c);
void set(HandshapeControls& controls, Control c, double value);

/// A control that was out of range: which, what was asked, what was used.
struct ClampedControl {
  Control control;
  double asked;
  double used;
};

/// Every clamp applied while turning controls into joint angles. Fixed
/// capacity (one entry per control) so the hot path never allocates.
struct ClampReport {
  std::array<ClampedControl, kControlCount> items{};
  int count = 0;
  bool empty() const { return count == 0; }
  const ClampedControl* begin() const { return items.data(); }
  const ClampedControl* end() const { return items.data() + count; }
};

/// One finger's joint angles after the correlations, radians, each relative to
/// the finger's rest frame M_i.
struct FingerJoints {
  double mcp_spread = 0;  ///< about the radiated x
  double mcp_twist = 0;   ///< spread-correlated twist about z, beyond the rest twist q_i
  double mcp_bend = 0;    ///< about the (twisted) y
  double pip = 0;
  double dip = 0;
};

/// The thumb's joint angles after the correlations, radians.
struct ThumbJoints {
  double cmc_bend = 0;    ///< θ
  double cmc_spread = 0;  ///< φ
  double cmc_twist = 0;   ///< opposition twist τ (pronation, >= 0), beyond the rest twist
  double mcp = 0;
  double ip = 0;
};

/// Every joint angle of a pose, radians. This is the kinematic state.
struct JointAngles {
  ThumbJoints thumb;
  std::array<FingerJoints, kFingerCount> fingers{};
  FingerJoints& finger(Finger f) { return fingers[index(f)]; }
  const FingerJoints& finger(Finger f) const { return fingers[index(f)]; }
};

/// The finger correlations of §3.1, §3.3 and §4 on already-clamped controls
/// (degrees in, radians out): spread-tied twist, bend = MCP to 90 then PIP,
/// DIP = 2/3 hook, PIP = max(bend part, hook part).
FingerJoints fingerJoints(const JointLimits& limits, const FingerControls& clamped);
/// The thumb correlation of §3.2 on already-clamped controls: the opposition
/// twist, zero below 60% of the spread range, up to 45 deg at full spread,
/// scaled by clamp(θ / 20 deg, 0, 1).
ThumbJoints thumbJoints(const JointLimits& limits, const ThumbControls& clamped);

/// Clamps every control to its range (recording each clamp in `report`, if
/// given) and applies every correlation. Does not allocate.
JointAngles jointAngles(const HandModel& model, const HandshapeControls& controls,
                        ClampReport* report = nullptr);

}  // namespace handshape
