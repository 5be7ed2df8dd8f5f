// Controls → joint angles: the rotational correlations of McDonald et al.
// §3.1 (spread-tied twist), §3.2 (thumb opposition twist), §3.3 and §4
// (bend = MCP then PIP, hook with DIP = 2/3 PIP, PIP = max of the two).

#include "handshape/controls/controls.h"

#include "handshape/controls/correlations.h"
#include "handshape/core/assert.h"
#include "handshape/core/math.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace handshape {
namespace {

constexpr std::array<std::string_view, kControlCount> kControlNames = {
    "thumb.spread", "thumb.bend",    "thumb.mcp",   "thumb.ip",    "index.spread", "index.bend",
    "index.hook",   "middle.spread", "middle.bend", "middle.hook", "ring.spread",  "ring.bend",
    "ring.hook",    "pinky.spread",  "pinky.bend",  "pinky.hook",
};

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

// One control: checked, clamped to its range, the clamp recorded.
inline double clampControl(const RangeDeg& range, Control id, double asked, ClampReport* report) {
  HANDSHAPE_ASSERT(std::isfinite(asked), "controls must be finite (parsers reject NaN/inf)");
  // RangeDeg::clamp for a finite value, as minsd/maxsd instead of branches.
  const double used = std::min(std::max(asked, range.min), range.max);
  if (report != nullptr && used != asked) [[unlikely]]
    report->items[static_cast<std::size_t>(report->count++)] = {id, asked, used};
  return used;
}

}  // namespace

std::string_view name(Control c) { return kControlNames[static_cast<std::size_t>(c)]; }

RangeDeg controlRange(const JointLimits& limits, Control c) {
  const int i = static_cast<int>(c);
  switch (c) {
    case Control::ThumbSpread:
      return limits.thumb_cmc_spread;
    case Control::ThumbBend:
      return limits.thumb_cmc_bend;
    case Control::ThumbMcp:
      return limits.thumb_mcp;
    case Control::ThumbIp:
      return limits.thumb_ip;
    default:
      break;
  }
  switch ((i - 4) % 3) {
    case 0:
      return limits.finger_mcp_spread;
    // §4: bend runs the MCP over its whole range, then the PIP over its own.
    case 1:
      return {limits.finger_mcp_bend.min, limits.finger_mcp_bend.max + limits.finger_pip.max};
    default:
      return {0.0, limits.finger_pip.max};
  }
}

double get(const HandshapeControls& controls, Control c) {
  const int i = static_cast<int>(c);
  switch (c) {
    case Control::ThumbSpread:
      return controls.thumb.spread;
    case Control::ThumbBend:
      return controls.thumb.bend;
    case Control::ThumbMcp:
      return controls.thumb.mcp;
    case Control::ThumbIp:
      return controls.thumb.ip;
    default:
      break;
  }
  const FingerControls& f = controls.fingers[static_cast<std::size_t>((i - 4) / 3)];
  switch ((i - 4) % 3) {
    case 0:
      return f.spread;
    case 1:
      return f.bend;
    default:
      return f.hook;
  }
}

void set(HandshapeControls& controls, Control c, double value) {
  const int i = static_cast<int>(c);
  switch (c) {
    case Control::ThumbSpread:
      controls.thumb.spread = value;
      return;
    case Control::ThumbBend:
      controls.thumb.bend = value;
      return;
    case Control::ThumbMcp:
      controls.thumb.mcp = value;
      return;
    case Control::ThumbIp:
      controls.thumb.ip = value;
      return;
    default:
      break;
  }
  FingerControls& f = controls.fingers[static_cast<std::size_t>((i - 4) / 3)];
  switch ((i - 4) % 3) {
    case 0:
      f.spread = value;
      return;
    case 1:
      f.bend = value;
      return;
    default:
      f.hook = value;
      return;
  }
}

namespace {

inline FingerJoints fingerJointsWith(const JointLimits& limits, const SpreadTwistRates& rates,
                                     const FingerControls& c) {
  FingerJoints j;
  j.mcp_spread = toRadians(c.spread);
  // §3.1: a twist of up to ±10° tied to spread, zero at spread 0 and at its
  // extreme at each spread limit. One sign for all fingers: with the rest
  // twists' signs (hand_model.cpp), a positive z twist turns a bent tip toward
  // +y, so this twist adds convergence as a finger moves away from the middle
  // finger (index toward -spread, ring and pinky toward +spread). The middle
  // finger follows the same rule: its twist leans its bent tip toward the
  // side it spreads to.
  const double per_degree = c.spread >= 0 ? rates.positive : rates.negative;
  j.mcp_twist = toRadians(c.spread * per_degree);
  // §3.3/§4: the bend turns the MCP first, up to its limit, then the PIP alone.
  j.mcp_bend = toRadians(limits.finger_mcp_bend.clamp(c.bend));
  const double pip_from_bend =
      std::clamp(c.bend - limits.finger_mcp_bend.max, 0.0, limits.finger_pip.max);
  // §3.3: hook bends PIP and DIP together, DIP = 2/3 PIP.
  const double pip_from_hook = c.hook;
  // §4: "we will set the PIP to the maximum rotation specified by the bend and
  // the hook sliders". The DIP follows the hook alone.
  j.pip = toRadians(std::max(pip_from_bend, pip_from_hook));
  j.dip = toRadians(limits.finger_dip.clamp(kDipPerPip * c.hook));
  return j;
}

}  // namespace

FingerJoints fingerJoints(const JointLimits& limits, const FingerControls& c) {
  return fingerJointsWith(limits, spreadTwistRates(limits), c);
}

ThumbJoints thumbJoints(const JointLimits& limits, const ThumbControls& c) {
  ThumbJoints j;
  j.cmc_bend = toRadians(c.bend);
  j.cmc_spread = toRadians(c.spread);
  const RangeDeg& phi = limits.thumb_cmc_spread;
  const double onset = thumbTwistOnsetDeg(limits);  // 58° by default
  const double spread_factor = clamp01((c.spread - onset) / (phi.max - onset));
  const double bend_factor = clamp01(c.bend / kThumbTwistFullBendDeg);
  j.cmc_twist = toRadians(limits.thumb_cmc_twist.min +
                          limits.thumb_cmc_twist.span() * spread_factor * bend_factor);
  j.mcp = toRadians(c.mcp);
  j.ip = toRadians(c.ip);
  return j;
}

JointAngles jointAngles(const HandModel& model, const HandshapeControls& controls,
                        ClampReport* report) {
  const JointLimits& limits = model.limits();
  // Clamp every control to its range (controlRange) without a branch or a
  // switch per control: RangeDeg::clamp for a finite value is min(max(v, lo),
  // hi). Finiteness is checked for all 16 at once.
  bool finite = true;
  auto clamp = [&finite](double v, double lo, double hi) {
    finite &= std::isfinite(v);
    return std::min(std::max(v, lo), hi);
  };
  HandshapeControls clamped;
  const ThumbControls& t = controls.thumb;
  clamped.thumb.spread = clamp(t.spread, limits.thumb_cmc_spread.min, limits.thumb_cmc_spread.max);
  clamped.thumb.bend = clamp(t.bend, limits.thumb_cmc_bend.min, limits.thumb_cmc_bend.max);
  clamped.thumb.mcp = clamp(t.mcp, limits.thumb_mcp.min, limits.thumb_mcp.max);
  clamped.thumb.ip = clamp(t.ip, limits.thumb_ip.min, limits.thumb_ip.max);
  const RangeDeg spread = controlRange(limits, Control::IndexSpread);
  const RangeDeg bend = controlRange(limits, Control::IndexBend);
  const RangeDeg hook = controlRange(limits, Control::IndexHook);
  for (Finger f : kFingers) {
    const FingerControls& c = controls.finger(f);
    FingerControls& used = clamped.finger(f);
    used.spread = clamp(c.spread, spread.min, spread.max);
    used.bend = clamp(c.bend, bend.min, bend.max);
    used.hook = clamp(c.hook, hook.min, hook.max);
  }
  if (report != nullptr) report->count = 0;
  if (!finite || report != nullptr) {
    // Control by control, in id order: asserts at the first control that is
    // not finite, and records each clamp.
    for (int i = 0; i < kControlCount; ++i) {
      const auto id = static_cast<Control>(i);
      clampControl(controlRange(limits, id), id, get(controls, id), report);
    }
  }
  JointAngles angles;
  angles.thumb = thumbJoints(limits, clamped.thumb);
  const SpreadTwistRates rates = spreadTwistRates(limits);
  for (Finger f : kFingers) angles.finger(f) = fingerJointsWith(limits, rates, clamped.finger(f));
  return angles;
}

}  // namespace handshape
