#include "handshape/animation/fingerspelling.h"

#include "handshape/animation/letter_movements.h"
#include "handshape/core/assert.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

namespace handshape {
namespace {

// The lax hand a double letter relaxes toward (docs/animation.md, "Double
// letters"): fingers slightly flexed, the thumb a little off the palm, as a
// hand at rest. Spreads are the letter's own, so only flexion bounces.
enum class Relax { Hand, Fingers, Thumb };
HandshapeControls relaxedToward(const HandshapeControls& c, double f, Relax what) {
  HandshapeControls out = c;
  const auto toward = [f](double& v, double target) { v += f * (target - v); };
  if (what != Relax::Fingers) {
    toward(out.thumb.spread, 30.0);
    toward(out.thumb.bend, 20.0);
    toward(out.thumb.mcp, 10.0);
    toward(out.thumb.ip, 10.0);
  }
  if (what == Relax::Thumb) return out;
  for (Finger finger : kFingers) {
    toward(out.finger(finger).bend, 30.0);
    toward(out.finger(finger).hook, 20.0);
  }
  return out;
}

// The entry whose handshape, contacts and allowances a letter uses: J uses I's.
const LibraryEntry* shapeEntry(const HandshapeLibrary& library, const LibraryEntry* entry) {
  if (entry->same_handshape_as.empty()) return entry;
  const LibraryEntry* base = library.findId(entry->same_handshape_as);
  return base ? base : entry;
}

std::string printable(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (std::isprint(u)) return std::string("'") + c + "'";
  static const char* hex = "0123456789abcdef";
  return std::string("byte 0x") + hex[u >> 4] + hex[u & 15];
}

Status checkSettings(const SpellSettings& s) {
  if (!(s.letters_per_second > 0 && s.letters_per_second <= 20))
    return Error{"rate: " + std::to_string(s.letters_per_second) + " letters/s is outside (0, 20]"};
  if (!(s.hold_fraction > 0 && s.hold_fraction < 1))
    return Error{"hold fraction: " + std::to_string(s.hold_fraction) + " is outside (0, 1)"};
  if (!(s.final_hold_s >= 0 && s.final_hold_s <= 60))
    return Error{"final hold: " + std::to_string(s.final_hold_s) + " s is outside [0, 60]"};
  if (!(s.double_letter_relax >= 0 && s.double_letter_relax <= 1))
    return Error{"double-letter relax: " + std::to_string(s.double_letter_relax) +
                 " is outside [0, 1]"};
  return Ok{};
}

std::string letterLabel(const SpelledLetter& l) {
  return std::string(1, static_cast<char>(std::toupper(static_cast<unsigned char>(l.character))));
}

}  // namespace

Result<Fingerspelling> spell(const HandModel& model, const HandshapeLibrary& library,
                             std::string_view text, const SpellSettings& s) {
  if (Status ok = checkSettings(s); !ok) return Error{ok.error()};
  if (text.empty()) return Error{"nothing to spell (empty text)"};
  if (text.size() > kMaxSpellLetters)
    return Error{"the text has " + std::to_string(text.size()) + " characters, over the limit of " +
                 std::to_string(kMaxSpellLetters)};
  Fingerspelling out;
  out.sequence.name = std::string(text);
  out.sequence.side = s.side;
  out.sequence.interpolation = s.plan ? Interpolation::Monotone : Interpolation::Smooth;
  const double slot = 1.0 / s.letters_per_second;
  // J and Z are held for their movement (animation/letter_movements.h): each
  // one's hold lasts the movement, and the letters after it start that much
  // later (the movement's extra time over an ordinary hold).
  std::vector<std::optional<HandshapeSequence>> movements;
  double extra = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const auto u = static_cast<unsigned char>(c);
    std::string name;
    if (std::isalpha(u) && u < 128)
      name = "letter:" + std::string(1, static_cast<char>(std::tolower(u)));
    else if (std::isdigit(u))
      name = "number:" + std::string(1, c);
    else
      return Error{"unknown character " + printable(c) + " at position " + std::to_string(i + 1) +
                   " (spell takes the letters A-Z and the digits 0-9)"};
    Result<const LibraryEntry*> entry = library.resolve(name);
    if (!entry)
      return Error{"character " + printable(c) + " at position " + std::to_string(i + 1) +
                   ": the library has no " + name + " (" + entry.error() + ")"};
    SpelledLetter l;
    l.character = c;
    l.position = i + 1;
    l.entry = entry.value();
    l.shape_entry = shapeEntry(library, l.entry);
    l.reference = name;
    l.hold_start = static_cast<double>(i) * slot + extra;
    l.hold_end = l.hold_start + s.hold_fraction * slot;
    std::optional<HandshapeSequence> movement;
    if (hasLetterMovement(l.entry->id)) {
      Result<HandshapeSequence> m = letterMovement(l.entry->id, l.shape_entry->handshape, s.side);
      HANDSHAPE_ASSERT(m.ok(), "J and Z have movements");
      movement = std::move(m).value();
      l.hold_end = l.hold_start + movement->duration();
      extra += std::max(0.0, movement->duration() - s.hold_fraction * slot);
    }
    movements.push_back(std::move(movement));
    out.letters.push_back(l);
  }
  SpelledLetter& last = out.letters.back();
  if (movements.back()) {
    last.hold_end += s.final_hold_s;  // the movement, then the final hold
  } else {
    last.hold_end = last.hold_start + std::max(s.hold_fraction * slot, s.final_hold_s);
    if (last.hold_end <= last.hold_start) last.hold_end = last.hold_start + s.hold_fraction * slot;
  }

  const auto key = [&](const SpelledLetter& l, double time) {
    SequenceKey k;
    k.time = time;
    k.handshape = l.shape_entry->handshape;
    k.handshape.side = s.side;
    // The letter's own orientation (H is U held sideways, P and Q point down).
    k.handshape.orientation = l.entry->handshape.orientation;
    k.reference = l.reference;
    return k;
  };
  // A movement's keys are inline: each carries its own orientation, which
  // a reference by name would not keep.
  const auto movementKey = [&](std::size_t letter, std::size_t index) {
    const SpelledLetter& l = out.letters[letter];
    SequenceKey k = movements[letter]->keys[index];
    k.time += l.hold_start;
    return k;
  };
  // The letter's first and last key (a movement's, or the held letter's).
  const auto firstKey = [&](std::size_t letter) {
    return movements[letter] ? movementKey(letter, 0)
                             : key(out.letters[letter], out.letters[letter].hold_start);
  };
  const auto lastKey = [&](std::size_t letter) {
    if (!movements[letter]) return key(out.letters[letter], out.letters[letter].hold_end);
    SequenceKey k = movementKey(letter, movements[letter]->keys.size() - 1);
    k.time = out.letters[letter].hold_end;
    return k;
  };
  for (std::size_t i = 0; i < out.letters.size(); ++i) {
    const SpelledLetter& l = out.letters[i];
    if (movements[i]) {
      for (std::size_t k = 0; k < movements[i]->keys.size(); ++k)
        out.sequence.keys.push_back(movementKey(i, k));
      if (out.sequence.keys.back().time < l.hold_end) out.sequence.keys.push_back(lastKey(i));
    } else {
      out.sequence.keys.push_back(key(l, l.hold_start));
      out.sequence.keys.push_back(key(l, l.hold_end));
    }
    if (i + 1 == out.letters.size()) break;
    const SpelledLetter& n = out.letters[i + 1];
    const HandshapeControls& a = l.shape_entry->handshape.controls;
    const HandshapeControls& b = n.shape_entry->handshape.controls;
    const OverlapAllowance allowance = overlapAllowance(
        s.planner.contacts, l.shape_entry->allowed_overlaps, n.shape_entry->allowed_overlaps);
    std::vector<Waypoint> initial;
    if (s.plan && l.shape_entry == n.shape_entry && s.double_letter_relax > 0) {
      // The bounce: the whole hand relaxes; where that takes the thumb
      // through a finger (S, I: the thumb lies across the fingers), the
      // fingers alone, or the thumb alone, then half and a quarter as far.
      // The first clear one is kept, else the least deep (docs/animation.md,
      // "Double letters").
      const double mid = 0.5 * (l.hold_end + n.hold_start);
      const double f = s.double_letter_relax;
      double best = std::numeric_limits<double>::infinity();
      bool clear = false;
      for (double fraction : {f, f / 2, f / 4}) {
        for (Relax what : {Relax::Hand, Relax::Fingers, Relax::Thumb}) {
          const Waypoint w{mid, relaxedToward(a, fraction, what)};
          const double worst = planTransition(model, a, l.hold_end, b, n.hold_start, allowance,
                                              s.planner, std::span(&w, 1), false)
                                   .worst_excess_mm;
          if (worst < best) {
            best = worst;
            initial = {w};
          }
          if ((clear = worst <= 0)) break;
        }
        if (clear) break;
      }
    }
    // A bounce that no variant makes clear is repaired by the planner like
    // any transition; only if that fails too is the letter held twice.
    PlannedTransition t = planTransition(model, a, l.hold_end, b, n.hold_start, allowance,
                                         s.planner, initial, s.plan);
    if (!initial.empty() && t.worst_excess_mm > 0)
      t = planTransition(model, a, l.hold_end, b, n.hold_start, allowance, s.planner, {}, s.plan);
    // Waypoints turn (and move) the hand from one letter's orientation (and
    // position) to the next's as the sequence itself would between the two
    // holds.
    HandshapeSequence turn;
    turn.interpolation = Interpolation::Smooth;
    turn.keys = {lastKey(i), firstKey(i + 1)};
    const bool turns = turn.keys[0].handshape.orientation != turn.keys[1].handshape.orientation;
    const bool moves = turn.hasTrajectory();
    for (const Waypoint& w : t.waypoints) {
      SequenceKey k;
      k.time = w.time;
      k.handshape.controls = w.controls;
      k.handshape.side = s.side;
      if (turns) k.handshape.orientation = sampleOrientation(turn, w.time);
      if (moves) k.position = samplePosition(turn, w.time);
      out.sequence.keys.push_back(k);
    }
    out.transitions.push_back(std::move(t));
  }
  HANDSHAPE_ASSERT(
      std::is_sorted(out.sequence.keys.begin(), out.sequence.keys.end(),
                     [](const SequenceKey& x, const SequenceKey& y) { return x.time < y.time; }),
      "spelled keys increase in time");
  return out;
}

MotionMeasures measureMotion(const HandModel& model, const Fingerspelling& sp, double fps,
                             const TransitionPlannerSettings& s) {
  HANDSHAPE_ASSERT(fps > 0 && !sp.letters.empty(), "a spelled sequence, sampled at fps > 0");
  MotionMeasures m;
  const std::span<const PartPair> pairs = collisionPairs();
  // One allowance per hold and per transition.
  std::vector<OverlapAllowance> hold_allow, move_allow;
  for (std::size_t i = 0; i < sp.letters.size(); ++i) {
    const LibraryEntry* e = sp.letters[i].shape_entry;
    hold_allow.push_back(overlapAllowance(s.contacts, e->allowed_overlaps, {}));
    if (i + 1 < sp.letters.size())
      move_allow.push_back(overlapAllowance(s.contacts, e->allowed_overlaps,
                                            sp.letters[i + 1].shape_entry->allowed_overlaps));
  }
  const double end = sp.sequence.duration();
  const auto count = static_cast<std::size_t>(std::floor(end * fps + 1e-9)) + 1;
  m.frames = count;
  constexpr int kAngles = 5 + 5 * kFingerCount;
  std::vector<std::array<double, kAngles>> angles(count);
  std::size_t letter = 0;
  for (std::size_t f = 0; f < count; ++f) {
    const double t = static_cast<double>(f) / fps;
    while (letter + 1 < sp.letters.size() && t >= sp.letters[letter + 1].hold_start) ++letter;
    const SpelledLetter& l = sp.letters[letter];
    const bool holding = t <= l.hold_end + 1e-12;
    const HandshapeControls c = sampleControls(model, sp.sequence, t);
    int pair = -1;
    const OverlapAllowance& allow = holding ? hold_allow[letter] : move_allow[letter];
    const double excess = worstExcess(model, c, allow, s.capsules, &pair);
    const auto where = [&] {
      std::string w = holding ? letterLabel(l) + " held"
                              : letterLabel(l) + "-" + letterLabel(sp.letters[letter + 1]);
      char buf[32];
      std::snprintf(buf, sizeof buf, " at %.3f s", t);
      return w + buf;
    };
    if (excess > 0) {
      ++m.penetrating_frames;
      if (excess > m.worst_penetration_mm) {
        m.worst_penetration_mm = excess;
        const PartPair& pp = pairs[static_cast<std::size_t>(pair)];
        m.worst_penetration_where =
            where() + ": " + std::string(name(pp.a)) + " / " + std::string(name(pp.b));
      }
    }
    HandPose pose;
    poseFromControls(model, c, pose);
    if (holding) {
      const HandCapsules caps = handCapsules(model, pose, s.capsules);
      for (const Contact& contact : l.shape_entry->contacts) {
        const ContactMeasure cm = measureContact(pose, caps, contact, s.contacts);
        const double miss = std::max(
            {0.0, contact.minGap(s.contacts) - cm.gap_mm, cm.gap_mm - contact.maxGap(s.contacts)});
        if (miss > m.worst_contact_miss_mm) {
          m.worst_contact_miss_mm = miss;
          m.worst_contact_where =
              where() + ": " + siteName(contact.a) + " / " + siteName(contact.b);
        }
        if (!contact.max_gap_mm && !contact.min_gap_mm)
          m.worst_touch_gap_mm = std::max(m.worst_touch_gap_mm, cm.gap_mm);
      }
    }
    const JointAngles j = jointAngles(model, c);
    auto& a = angles[f];
    a[0] = j.thumb.cmc_bend, a[1] = j.thumb.cmc_spread, a[2] = j.thumb.cmc_twist;
    a[3] = j.thumb.mcp, a[4] = j.thumb.ip;
    for (Finger fi : kFingers) {
      const FingerJoints& fj = j.finger(fi);
      const std::size_t o = 5 + 5 * index(fi);
      a[o] = fj.mcp_spread, a[o + 1] = fj.mcp_twist, a[o + 2] = fj.mcp_bend;
      a[o + 3] = fj.pip, a[o + 4] = fj.dip;
    }
  }
  const double deg = kRadToDeg;
  for (std::size_t f = 1; f + 1 < count; ++f) {
    for (int k = 0; k < kAngles; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      const double v = (angles[f + 1][kk] - angles[f - 1][kk]) * fps / 2.0 * deg;
      const double acc =
          (angles[f + 1][kk] - 2 * angles[f][kk] + angles[f - 1][kk]) * fps * fps * deg;
      if (std::abs(v) > m.peak_speed_deg_s) {
        m.peak_speed_deg_s = std::abs(v);
        char buf[48];
        std::snprintf(buf, sizeof buf, " at %.3f s", static_cast<double>(f) / fps);
        m.peak_speed_where = sp.sequence.name + buf;
      }
      m.peak_acceleration_deg_s2 = std::max(m.peak_acceleration_deg_s2, std::abs(acc));
    }
  }
  return m;
}

LetterPairReport letterPairReport(const HandModel& model, const HandshapeLibrary& library,
                                  const SpellSettings& settings, double fps) {
  LetterPairReport r;
  const auto worse = [](MotionMeasures& into, const MotionMeasures& m) {
    into.frames += m.frames;
    into.penetrating_frames += m.penetrating_frames;
    if (m.worst_penetration_mm > into.worst_penetration_mm) {
      into.worst_penetration_mm = m.worst_penetration_mm;
      into.worst_penetration_where = m.worst_penetration_where;
    }
    if (m.worst_contact_miss_mm > into.worst_contact_miss_mm) {
      into.worst_contact_miss_mm = m.worst_contact_miss_mm;
      into.worst_contact_where = m.worst_contact_where;
    }
    into.worst_touch_gap_mm = std::max(into.worst_touch_gap_mm, m.worst_touch_gap_mm);
    if (m.peak_speed_deg_s > into.peak_speed_deg_s) {
      into.peak_speed_deg_s = m.peak_speed_deg_s;
      into.peak_speed_where = m.peak_speed_where;
    }
    into.peak_acceleration_deg_s2 =
        std::max(into.peak_acceleration_deg_s2, m.peak_acceleration_deg_s2);
  };
  for (char a = 'A'; a <= 'Z'; ++a) {
    for (char b = 'A'; b <= 'Z'; ++b) {
      const std::string text{a, b};
      for (bool plan : {true, false}) {
        SpellSettings s = settings;
        s.plan = plan;
        Result<Fingerspelling> sp = spell(model, library, text, s);
        HANDSHAPE_ASSERT(sp.ok(), "the library spells every letter");
        const MotionMeasures m = measureMotion(model, sp.value(), fps, s.planner);
        worse(plan ? r.planned : r.straight, m);
        if (m.worst_penetration_mm > 0) {
          ++(plan ? r.planned_penetrating_pairs : r.straight_penetrating_pairs);
          if (plan) {
            char depth[32];
            std::snprintf(depth, sizeof depth, " %.2f mm", m.worst_penetration_mm);
            const std::string& w = m.worst_penetration_where;
            const std::size_t colon = w.find(": ");
            r.planned_failures.push_back(
                std::string{a, '-', b} + depth +
                (colon == std::string::npos ? "" : " (" + w.substr(colon + 2) + ")"));
          }
        }
        if (plan) {
          const std::size_t n = sp.value().transitions[0].waypoints.size();
          r.waypoints += n - (a == b && s.double_letter_relax > 0 && n > 0 ? 1u : 0u);
        }
      }
      ++r.pairs;
    }
  }
  return r;
}

}  // namespace handshape
