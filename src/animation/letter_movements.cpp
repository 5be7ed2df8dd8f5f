// J and Z as movements (docs/animation.md, "J and Z"). The paths follow the
// library's descriptions of the two letters (data/handshapes/alphabet.json,
// "movement": Wikipedia's American manual alphabet, citing Tennant & Brown
// 1998); the sizes and durations are this project's choices, stated and
// argued in docs/animation.md.

#include "handshape/animation/letter_movements.h"

#include "handshape/core/assert.h"

#include <array>

namespace handshape {
namespace {

// Z: the stroke's width and height (mm, the signer's space) and the key
// times (s) of its four corners.
constexpr double kZWidthMm = 150.0;
constexpr double kZHeightMm = 120.0;
constexpr std::array<double, 4> kZCornerTimes = {0.0, 0.22, 0.48, 0.70};

// J: key times (s), the wrist's centre at each (mm) and the wrist's angles
// (degrees): down 70 mm with the forearm still, then the forearm supinates
// from 10° of pronation to 80° of supination (90°, within the AAOS range
// of 80° each way, docs/model.md) while the wrist flexes a little and
// deviates toward the ulna, and the hand drifts toward the midline and the
// body as the hook of the J comes up.
struct JKey {
  double time;
  Vec3 position;
  WristAngles wrist;
};
constexpr double kJStartPronationDeg = 10.0;
const std::array<JKey, 4> kJKeys = {{
    {0.00, Vec3(0, 0, 0), {.flexion = 0, .deviation = 0, .forearm_rotation = kJStartPronationDeg}},
    {0.30,
     Vec3(0, -70, 0),
     {.flexion = 0, .deviation = 0, .forearm_rotation = kJStartPronationDeg}},
    {0.55, Vec3(15, -80, -10), {.flexion = 8, .deviation = -6, .forearm_rotation = -40}},
    {0.75, Vec3(30, -65, -20), {.flexion = 15, .deviation = -10, .forearm_rotation = -80}},
}};

SequenceKey keyAt(double time, const Handshape& shape, const Vec3& position,
                  const HandOrientation& orientation) {
  SequenceKey k;
  k.time = time;
  k.handshape = shape;
  k.handshape.side = Side::Right;
  k.handshape.orientation = orientation;
  k.position = position;
  return k;
}

HandOrientation fromRotation(const Mat3& signer_from_palm, const WristAngles& wrist) {
  Result<HandOrientation> o =
      makeOrientation(signer_from_palm.col(2), signer_from_palm.col(0), wrist);
  HANDSHAPE_ASSERT(o.ok(), "a rotation's columns are perpendicular unit vectors");
  return o.value();
}

HandshapeSequence zMovement(const Handshape& shape) {
  HandshapeSequence seq;
  seq.name = "Z";
  seq.interpolation = Interpolation::Monotone;
  // The citation orientation, index up, palm forward, held; the hand moves.
  // +X is the signer's left: the Z starts at the top on the signer's left.
  const double x = kZWidthMm / 2, y = kZHeightMm / 2;
  const std::array<Vec3, 4> corners = {Vec3(x, y, 0), Vec3(-x, y, 0), Vec3(x, -y, 0),
                                       Vec3(-x, -y, 0)};
  for (std::size_t i = 0; i < corners.size(); ++i)
    seq.keys.push_back(keyAt(kZCornerTimes[i], shape, corners[i], HandOrientation{}));
  return seq;
}

HandshapeSequence jMovement(const Handshape& shape) {
  HandshapeSequence seq;
  seq.name = "J";
  seq.interpolation = Interpolation::Monotone;
  // The forearm holds still while the wrist's angles change: the palm's
  // frame is forearm · forearmFromPalm(wrist) (docs/conventions.md, "Wrist
  // and forearm"). The forearm is placed so that the J ends with the fingers
  // up and the palm facing the signer.
  const Mat3 end = makeOrientation(Vec3::UnitY(), -Vec3::UnitZ()).value().signerFromPalm();
  const Mat3 forearm = end * forearmFromPalm(kJKeys.back().wrist).transpose();
  for (const JKey& k : kJKeys)
    seq.keys.push_back(keyAt(k.time, shape, k.position,
                             fromRotation(forearm * forearmFromPalm(k.wrist), k.wrist)));
  return seq;
}

}  // namespace

bool hasLetterMovement(std::string_view entry_id) { return entry_id == "j" || entry_id == "z"; }

Result<HandshapeSequence> letterMovement(std::string_view entry_id, const Handshape& handshape,
                                         Side side) {
  if (!hasLetterMovement(entry_id))
    return Error{"'" + std::string(entry_id) + "' has no movement (only j and z do)"};
  const HandshapeSequence right = entry_id == "j" ? jMovement(handshape) : zMovement(handshape);
  return side == Side::Right ? right : sequenceForSide(right, side);
}

}  // namespace handshape
