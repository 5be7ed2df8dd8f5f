#pragma once
// The fingerspelled letters made by a movement, J and Z (docs/animation.md,
// "J and Z"): handshape-sequence/1 animations of their handshapes (I's and
// 1's, `same_handshape_as` in the library) with the orientation, the wrist's
// angles and the root trajectory (SequenceKey::position) that trace the
// letter.
//
//   J: the pinky tip draws a J: the hand moves down, then the forearm
//      supinates 90° (with a little flexion and ulnar deviation), which swings
//      the pinky tip toward the signer's midline and toward the body.
//   Z: the index tip draws a Z as the signer sees it: to the signer's right,
//      diagonally down to the left, then to the right again, by moving the
//      hand in space with the orientation held.

#include "handshape/core/result.h"
#include "handshape/formats/handshape_sequence.h"

#include <string_view>

namespace handshape {

/// Whether the library entry `entry_id` ("j", "z") is traced by a movement.
bool hasLetterMovement(std::string_view entry_id);

/// The movement of the letter `entry_id` ("j" or "z") made with `handshape`
/// (its controls; its own orientation is replaced), for `side` (a left hand
/// mirrors it, sequenceForSide). The keys are inline (each has its own
/// orientation) and start at time 0 with the wrist's centre at the origin.
/// Error for any other id.
Result<HandshapeSequence> letterMovement(std::string_view entry_id, const Handshape& handshape,
                                         Side side = Side::Right);

}  // namespace handshape
