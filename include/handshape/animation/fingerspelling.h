#pragma once
// Fingerspelling: text → a timed handshape-sequence/1 (docs/animation.md).
//
// Each character is one letter of the handshape library (A-Z by their
// "letter" names, 0-9 by their "number" names). J and Z are traced by their
// movements (animation/letter_movements.h; docs/animation.md, "J and Z"),
// with their handshapes, I and 1.
//
// Timing: every letter has a slot of 1 / letters_per_second seconds, of which
// hold_fraction is spent holding the letter's exact key pose and the rest
// moving to the next; the last letter is held for max(the slot's hold,
// final_hold_s). A J or Z is "held" for its whole movement (then, if last,
// final_hold_s more), and every letter after it starts later by the
// movement's time beyond an ordinary hold. Transitions are planned
// (animation/transition_planner.h) so that no capsules interpenetrate. A
// double letter (LL, SS) is re-formed: the hand relaxes part of the way
// toward a lax hand between the two holds and closes again, Lifeprint's
// "relax and reform" (docs/animation.md).

#include "handshape/animation/transition_planner.h"
#include "handshape/core/result.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/library/handshape_library.h"
#include "handshape/model/hand_model.h"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace handshape {

/// The most characters one call spells (250 s at the default rate).
inline constexpr std::size_t kMaxSpellLetters = 1000;

/// Timing and style of the spelling. Seconds and letters per second.
struct SpellSettings {
  /// Letters per second: 4, a fluent rate (natural production 2-6 letters/s,
  /// Reed et al. 1990; docs/animation.md). (0, 20].
  double letters_per_second = 4.0;
  /// Fraction of a letter's slot spent holding its key pose, (0, 1): 0.4,
  /// i.e. 100 ms held and 150 ms moving at 4 letters/s, the split of
  /// Duchnowski et al. 2000's 100 ms pause / 150 ms transition (docs/animation.md).
  double hold_fraction = 0.4;
  /// The last letter is held at least this long, seconds, >= 0.
  double final_hold_s = 0.4;
  Side side = Side::Right;
  /// Double letters: the fraction of the way toward the lax hand (below)
  /// that the hand relaxes between the two holds, [0, 1]. 0.3 opens a fist's
  /// fingers ~35 deg: visible, yet far from any other letter.
  double double_letter_relax = 0.3;
  /// Plan transitions around collisions and bounce double letters (false:
  /// the straight baseline, the same holds joined by smooth interpolation).
  bool plan = true;
  TransitionPlannerSettings planner;
};

/// One spelled character.
struct SpelledLetter {
  char character = 0;
  std::size_t position = 0;                   ///< 1-based, in the text
  const LibraryEntry* entry = nullptr;        ///< the letter's entry ("j")
  const LibraryEntry* shape_entry = nullptr;  ///< whose handshape and contacts it uses ("i")
  std::string reference;                      ///< the name it resolved: "letter:j", "number:7"
  double hold_start = 0;                      ///< seconds
  double hold_end = 0;  ///< for J and Z, the end of the movement (and of the final hold)
};

/// A spelled text: the sequence to export and how it was made.
struct Fingerspelling {
  HandshapeSequence sequence;
  std::vector<SpelledLetter> letters;
  std::vector<PlannedTransition> transitions;  ///< letters.size() - 1
};

/// Spells `text`. Errors (nothing else is made): an empty text, more than
/// kMaxSpellLetters characters, settings out of range, or a character with
/// no letter: "unknown character '#' at position 3 (spell takes A-Z and 0-9)".
Result<Fingerspelling> spell(const HandModel& model, const HandshapeLibrary& library,
                             std::string_view text, const SpellSettings& settings = {});

/// What a spelled sequence does, measured on the frames i / fps.
struct MotionMeasures {
  std::size_t frames = 0;
  /// Worst depth beyond the allowance (overlapAllowance of the letters around
  /// the frame), mm; 0 when no frame penetrates.
  double worst_penetration_mm = 0;
  std::string worst_penetration_where;  ///< "E-L at 0.212 s: thumb.distal / middle.distal"
  std::size_t penetrating_frames = 0;
  /// Worst distance of a required contact's gap outside its range during the
  /// holds, mm (0: every contact holds its gap).
  double worst_contact_miss_mm = 0;
  /// Largest gap of a touching contact (default range) during the holds, mm.
  double worst_touch_gap_mm = 0;
  std::string worst_contact_where;
  /// Peak joint angular speed and acceleration over the joint angles (after
  /// the correlations), deg/s and deg/s², by central differences.
  double peak_speed_deg_s = 0;
  std::string peak_speed_where;
  double peak_acceleration_deg_s2 = 0;
};
MotionMeasures measureMotion(const HandModel& model, const Fingerspelling& spelled, double fps,
                             const TransitionPlannerSettings& settings = {});

/// Every ordered pair of letters A-Z spelled alone ("AB"), planned and
/// straight, measured at `fps`: the report of docs/animation.md.
struct LetterPairReport {
  std::size_t pairs = 0;
  MotionMeasures planned;   ///< the worst over pairs, field by field
  MotionMeasures straight;  ///< the same letters, straight interpolation
  std::size_t planned_penetrating_pairs = 0;
  std::size_t straight_penetrating_pairs = 0;
  std::size_t waypoints = 0;  ///< planned waypoints over all pairs (bounces excluded)
  /// The pairs the planner leaves penetrating, with their worst depth (mm)
  /// and where: "E-T 2.41 (thumb.distal / index.distal)".
  std::vector<std::string> planned_failures;
};
LetterPairReport letterPairReport(const HandModel& model, const HandshapeLibrary& library,
                                  const SpellSettings& settings, double fps);

}  // namespace handshape
