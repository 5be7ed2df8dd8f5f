#include "handshape/animation/fingerspelling.h"

#include "handshape/animation/letter_movements.h"
#include "handshape/formats/bvh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/tolerances.h"
#include <cmath>

namespace handshape {
namespace {

using ::testing::HasSubstr;
using testing::kAngleExactDeg;

const HandModel& model() { return HandModel::standard(); }
const HandshapeLibrary& library() { return HandshapeLibrary::builtin(); }

Fingerspelling spelled(std::string_view text, const SpellSettings& s = {}) {
  Result<Fingerspelling> r = spell(model(), library(), text, s);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error());
  return r.ok() ? std::move(r).value() : Fingerspelling{};
}

double maxControlDifference(const HandshapeControls& a, const HandshapeControls& b) {
  double d = 0;
  for (int i = 0; i < kControlCount; ++i)
    d = std::max(d, std::abs(get(a, static_cast<Control>(i)) - get(b, static_cast<Control>(i))));
  return d;
}

TEST(Spell, LettersAreHeldAtTheirSlotsWithTheLibrarysShapes) {
  SpellSettings s;
  s.letters_per_second = 5.0;
  s.hold_fraction = 0.5;
  s.final_hold_s = 0.7;
  s.side = Side::Left;
  const Fingerspelling sp = spelled("Hat", s);
  ASSERT_EQ(sp.letters.size(), 3u);
  EXPECT_EQ(sp.sequence.side, Side::Left);
  EXPECT_EQ(sp.sequence.interpolation, Interpolation::Monotone);
  EXPECT_EQ(sp.transitions.size(), 2u);
  const char* ids[] = {"h", "a", "t"};
  for (std::size_t i = 0; i < 3; ++i) {
    const SpelledLetter& l = sp.letters[i];
    EXPECT_EQ(l.entry->id, ids[i]);
    EXPECT_EQ(l.position, i + 1);
    EXPECT_NEAR(l.hold_start, 0.2 * static_cast<double>(i), 1e-12);
    const double hold = i == 2 ? 0.7 : 0.1;
    EXPECT_NEAR(l.hold_end - l.hold_start, hold, 1e-12);
    // The hold is the library's key pose, exactly, from start to end.
    for (double t : {l.hold_start, 0.5 * (l.hold_start + l.hold_end), l.hold_end})
      EXPECT_LT(maxControlDifference(sampleControls(model(), sp.sequence, t),
                                     l.shape_entry->handshape.controls),
                kAngleExactDeg)
          << ids[i] << " at " << t;
  }
  EXPECT_NEAR(sp.sequence.duration(), 0.4 + 0.7, 1e-12);
  // Holds are written as the names they resolved, so the file reads back
  // through the library.
  EXPECT_EQ(sp.sequence.keys.front().reference, "letter:h");
  const nlohmann::json j = toJson(sp.sequence);
  Result<HandshapeSequence> back =
      handshapeSequenceFromJson(j, [](std::string_view n) -> Result<Handshape> {
        Result<const LibraryEntry*> e = library().resolve(n);
        if (!e) return Error{e.error()};
        return e.value()->handshape;
      });
  ASSERT_TRUE(back.ok()) << back.error();
  ASSERT_EQ(back.value().keys.size(), sp.sequence.keys.size());
  for (double t = 0; t < sp.sequence.duration(); t += 0.01)
    EXPECT_LT(maxControlDifference(sampleControls(model(), back.value(), t),
                                   sampleControls(model(), sp.sequence, t)),
              1e-6);
}

TEST(Spell, JAndZUseTheHandshapesOfIAndOne_DigitsTheirNumbers) {
  const Fingerspelling sp = spelled("jz07");
  ASSERT_EQ(sp.letters.size(), 4u);
  EXPECT_EQ(sp.letters[0].entry->id, "j");
  EXPECT_EQ(sp.letters[0].shape_entry->id, "i");
  EXPECT_EQ(sp.letters[1].shape_entry->id, "1");
  EXPECT_EQ(sp.letters[2].shape_entry->id, "o");
  EXPECT_EQ(sp.letters[3].shape_entry->id, "7");
  EXPECT_EQ(sp.letters[3].reference, "number:7");
  EXPECT_EQ(sp.letters[0].shape_entry->handshape.controls,
            library().findId("i")->handshape.controls);
}

// J and Z are spelled as their movements (animation/letter_movements.h):
// the hold lasts the movement, the hand moves along its trajectory and turns
// with its orientations, and the letters after it start later.
TEST(Spell, JAndZAreTracedByTheirMovements) {
  const Fingerspelling sp = spelled("ajaz");
  ASSERT_EQ(sp.letters.size(), 4u);
  EXPECT_TRUE(sp.sequence.hasTrajectory());
  const SpelledLetter& j = sp.letters[1];
  const SpelledLetter& z = sp.letters[3];
  const HandshapeSequence jm = letterMovement("j", library().findId("i")->handshape).value();
  const HandshapeSequence zm = letterMovement("z", library().findId("1")->handshape).value();
  EXPECT_NEAR(j.hold_end - j.hold_start, jm.duration(), 1e-12);
  // The letter after J starts the J's extra time later than its slot.
  const double slot = 0.25, hold = 0.4 * slot;
  EXPECT_NEAR(sp.letters[2].hold_start, 2 * slot + jm.duration() - hold, 1e-12);
  // During the J the hand is where the movement puts it.
  for (double u : {0.0, 0.3, 0.5, 0.75}) {
    const double t = j.hold_start + u;
    EXPECT_LT((samplePosition(sp.sequence, t) - samplePosition(jm, u)).norm(), 1e-9) << u;
    EXPECT_LT((sampleOrientation(sp.sequence, t).signerFromPalm() -
               sampleOrientation(jm, u).signerFromPalm())
                  .norm(),
              1e-9)
        << u;
  }
  // A's and the second A's holds are at the origin in the citation form.
  for (const SpelledLetter* l : {&sp.letters[0], &sp.letters[2]}) {
    EXPECT_TRUE(samplePosition(sp.sequence, l->hold_start).isZero(1e-12));
    EXPECT_TRUE(sampleOrientation(sp.sequence, l->hold_end).isCitation());
  }
  // Z (the last letter): its corners, then the final hold.
  for (std::size_t k = 0; k < zm.keys.size(); ++k)
    EXPECT_LT(
        (samplePosition(sp.sequence, z.hold_start + zm.keys[k].time) - *zm.keys[k].position).norm(),
        1e-9);
  EXPECT_NEAR(z.hold_end, z.hold_start + zm.duration() + 0.4, 1e-12);
  // Written as JSON and read back, the trajectory and the turns survive.
  const auto resolver = [](std::string_view name) -> Result<Handshape> {
    Result<const LibraryEntry*> e = library().resolve(name);
    if (!e) return Error{e.error()};
    return e.value()->handshape;
  };
  Result<HandshapeSequence> back = handshapeSequenceFromJson(toJson(sp.sequence), resolver);
  ASSERT_TRUE(back.ok()) << back.error();
  for (double t = 0; t < sp.sequence.duration(); t += 0.01) {
    EXPECT_LT((samplePosition(back.value(), t) - samplePosition(sp.sequence, t)).norm(), 1e-9);
    EXPECT_LT((sampleOrientation(back.value(), t).signerFromPalm() -
               sampleOrientation(sp.sequence, t).signerFromPalm())
                  .norm(),
              1e-9);
  }
}

TEST(Spell, UnknownCharactersAndBadSettingsAreErrorsNamingThem) {
  Result<Fingerspelling> r = spell(model(), library(), "AB#C");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("'#' at position 3"));
  r = spell(model(), library(), "no space");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("' ' at position 3"));
  r = spell(model(), library(), "caf\xc3\xa9");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("byte 0xc3 at position 4"));
  r = spell(model(), library(), "");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("empty"));
  EXPECT_FALSE(spell(model(), library(), std::string(kMaxSpellLetters + 1, 'a')).ok());
  SpellSettings s;
  s.hold_fraction = 1.0;
  r = spell(model(), library(), "ab", s);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("hold fraction"));
  s = {};
  s.letters_per_second = 0;
  EXPECT_THAT(spell(model(), library(), "ab", s).error(), HasSubstr("rate"));
}

// LL: between the two holds the hand relaxes and re-forms the letter, rather
// than holding still twice; the planned straight baseline has no bounce.
TEST(Spell, DoubleLettersReformBetweenTheirHolds) {
  const Fingerspelling sp = spelled("LL");
  const HandshapeControls& l = sp.letters[0].shape_entry->handshape.controls;
  const double mid = 0.5 * (sp.letters[0].hold_end + sp.letters[1].hold_start);
  const double away = maxControlDifference(sampleControls(model(), sp.sequence, mid), l);
  EXPECT_GT(away, 10.0);  // a visible re-forming (relax 0.3 of a fist's ~150 deg bend)
  EXPECT_LT(maxControlDifference(sampleControls(model(), sp.sequence, sp.letters[1].hold_start), l),
            kAngleExactDeg);
  SpellSettings straight;
  straight.plan = false;
  const Fingerspelling flat = spelled("LL", straight);
  EXPECT_LT(maxControlDifference(sampleControls(model(), flat.sequence, mid), l), kAngleExactDeg);
  SpellSettings none;
  none.double_letter_relax = 0;
  EXPECT_LT(maxControlDifference(sampleControls(model(), spelled("LL", none).sequence, mid), l),
            kAngleExactDeg);
}

// Every doubled letter re-forms, S and T included (their thumb lies across
// the fingers, so the planner repairs the bounce), and none penetrates.
TEST(Spell, EveryDoubleLetterBounces) {
  for (char c = 'A'; c <= 'Z'; ++c) {
    const Fingerspelling sp = spelled(std::string(2, c));
    const HandshapeControls& shape = sp.letters[0].shape_entry->handshape.controls;
    double away = 0;
    for (double t = sp.letters[0].hold_end; t < sp.letters[1].hold_start; t += 0.005)
      away = std::max(away, maxControlDifference(sampleControls(model(), sp.sequence, t), shape));
    EXPECT_GT(away, 1.0) << c << c;
    EXPECT_EQ(measureMotion(model(), sp, 60.0).worst_penetration_mm, 0.0) << c << c;
  }
}

// The HELLO: between E and L the thumb passed through the middle
// finger under straight interpolation; planned, no frame penetrates, and the
// contacts of every held letter hold.
TEST(Spell, HelloPlannedHasNoPenetrationAndKeepsContacts) {
  SpellSettings straight;
  straight.plan = false;
  const MotionMeasures before = measureMotion(model(), spelled("HELLO", straight), 60.0);
  EXPECT_GT(before.worst_penetration_mm, 1.0);
  const Fingerspelling planned = spelled("HELLO");
  const MotionMeasures after = measureMotion(model(), planned, 60.0);
  EXPECT_EQ(after.worst_penetration_mm, 0.0) << after.worst_penetration_where;
  EXPECT_EQ(after.penetrating_frames, 0u);
  EXPECT_EQ(after.worst_contact_miss_mm, 0.0) << after.worst_contact_where;
  for (const PlannedTransition& t : planned.transitions) EXPECT_LE(t.worst_excess_mm, 0.0);
}

TEST(Spell, ContactLettersKeepTheirContactsWhileHeld) {
  const MotionMeasures m = measureMotion(model(), spelled("DFOXTE"), 60.0);
  EXPECT_EQ(m.worst_contact_miss_mm, 0.0) << m.worst_contact_where;
  EXPECT_LE(m.worst_touch_gap_mm, ContactSettings{}.max_touch_gap_mm);
}

// H is U held sideways: spelling "UH" keeps U upright, turns the hand
// between the two holds, and holds H pointing to the signer's left; the
// exported BVH's root joint carries the turn.
TEST(Spell, OrientationLettersTurnTheHandBetweenHolds) {
  const Fingerspelling sp = spelled("UH");
  ASSERT_EQ(sp.letters.size(), 2u);
  const SpelledLetter& u = sp.letters[0];
  const SpelledLetter& h = sp.letters[1];
  const HandOrientation at_u = sampleOrientation(sp.sequence, 0.5 * (u.hold_start + u.hold_end));
  const HandOrientation at_h = sampleOrientation(sp.sequence, 0.5 * (h.hold_start + h.hold_end));
  EXPECT_TRUE(at_u.fingers.isApprox(Vec3::UnitY(), 1e-9)) << at_u.fingers.transpose();
  EXPECT_TRUE(at_h.fingers.isApprox(Vec3::UnitX(), 1e-9)) << at_h.fingers.transpose();
  EXPECT_TRUE(at_h.palm.isApprox(-Vec3::UnitZ(), 1e-9)) << at_h.palm.transpose();
  // Halfway through the transition the fingers are between up and left.
  const HandOrientation mid = sampleOrientation(sp.sequence, 0.5 * (u.hold_end + h.hold_start));
  EXPECT_GT(mid.fingers.x(), 0.2);
  EXPECT_GT(mid.fingers.y(), 0.2);
  EXPECT_NEAR(mid.fingers.norm(), 1, 1e-9);

  Result<BvhClip> clip = parseBvh(bvhFromSequence(model(), sp.sequence, 30));
  ASSERT_TRUE(clip.ok()) << clip.error();
  auto middleTipDirection = [&](double t) {
    const BvhPositions p =
        bvhPositions(clip.value(), static_cast<std::size_t>(std::lround(t * 30)));
    return Vec3((p.end_sites[2] - p.joints[0]).normalized());
  };
  EXPECT_GT(middleTipDirection(u.hold_start).dot(Vec3::UnitY()), 0.99);
  EXPECT_GT(middleTipDirection(h.hold_end).dot(Vec3::UnitX()), 0.99);
}

}  // namespace
}  // namespace handshape
