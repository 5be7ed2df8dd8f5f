// Pose → notation (docs/notation.md): HamNoSys, gestural SiGML, ASL-LEX and
// SLPAA features, each with its margin.

#include "handshape/core/math.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/collision.h"
#include "handshape/library/contacts.h"
#include "handshape/notation/notation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace handshape {
namespace {

using nlohmann::ordered_json;

// docs/notation.md, "Finger shapes": the MCP and PIP classes of the library's
// classification (the DIP follows the PIP at 2/3 in the model, §3.3).
FingerShape shapeOf(JointClass mcp, JointClass pip) {
  using J = JointClass;
  if (pip == J::Extended) return mcp == J::Extended ? FingerShape::Straight : FingerShape::Bent;
  if (pip == J::Intermediate)
    return mcp == J::Flexed ? FingerShape::DoubleBent : FingerShape::Round;
  if (mcp == J::Extended) return FingerShape::Hooked;
  return mcp == J::Intermediate ? FingerShape::DoubleHooked : FingerShape::Closed;
}

// What HamNoSys can write: Round has no symbol of its own (docs/notation.md).
FingerShape written(FingerShape s) { return s == FingerShape::Round ? FingerShape::DoubleBent : s; }

// A cee's fingers curve from a nearly straight MCP (docs/notation.md, "Base form").
bool curved(FingerShape s) { return s == FingerShape::Round || s == FingerShape::Hooked; }

std::string joinLetter(JointClass c) { return std::string(1, letter(c)); }

// A measure against one threshold: `above` at or above it, else `below`.
FeatureMargin boundary(std::string feature, double measure, double threshold, std::string above,
                       std::string below, std::string unit) {
  FeatureMargin m;
  m.feature = std::move(feature);
  const bool is_above = measure >= threshold;
  m.value = is_above ? above : below;
  m.alternative = is_above ? below : above;
  m.measure = measure;
  m.threshold = threshold;
  m.margin = std::abs(measure - threshold);
  m.unit = std::move(unit);
  return m;
}

// A joint angle against its two class bounds: the nearer one.
FeatureMargin jointMargin(std::string feature, double degrees, const std::array<double, 2>& b) {
  const int nearer = std::abs(degrees - b[0]) <= std::abs(degrees - b[1]) ? 0 : 1;
  if (nearer == 0) return boundary(std::move(feature), degrees, b[0], "i", "E", "deg");
  return boundary(std::move(feature), degrees, b[1], "F", "i", "deg");
}

// The thumb's distal phalanx to the nearest of `parts`, mm (negative: overlap).
double thumbGap(const HandCapsules& caps, std::initializer_list<Part> exclude_fingers_of,
                bool include_palm) {
  double best = std::numeric_limits<double>::infinity();
  for (int p = static_cast<int>(Part::IndexProximal); p < kPartCount; ++p) {
    const Part part = static_cast<Part>(p);
    const bool palm = p >= static_cast<int>(Part::PalmIndex);
    if (palm && !include_palm) continue;
    bool skip = false;
    for (Part e : exclude_fingers_of)
      if (!palm && (p - 3) / 3 == (static_cast<int>(e) - 3) / 3) skip = true;
    if (skip) continue;
    best = std::min(best, surfaceGap(caps, Part::ThumbDistal, part));
  }
  return best;
}

// Tip to tip: the distal halves of the thumb's and a finger's last phalanx.
double tipGap(const HandPose& pose, const HandCapsules& caps, Finger f) {
  Contact c;
  c.a = ContactSite{Part::ThumbDistal, Surface::Any, 0.5, 1.0};
  c.b = ContactSite{distalPart(f), Surface::Any, 0.5, 1.0};
  return measureContact(pose, caps, c).gap_mm;
}

struct BaseSet {
  BaseForm together;
  BaseForm spread;
  std::array<bool, kFingerCount> fingers;
};
constexpr std::array<BaseSet, 4> kOpenBases = {{
    {BaseForm::Fist, BaseForm::Fist, {false, false, false, false}},
    {BaseForm::Finger2, BaseForm::Finger2, {true, false, false, false}},
    {BaseForm::Finger23, BaseForm::Finger23Spread, {true, true, false, false}},
    {BaseForm::FlatHand, BaseForm::Finger2345, {true, true, true, true}},
}};

// Which fingers a base form selects (its shape modifier applies to them);
// the others are closed, or for the "open" thumb combinations straight.
std::array<bool, kFingerCount> selectedBy(BaseForm b) {
  switch (b) {
    case BaseForm::Fist:
      return {false, false, false, false};
    case BaseForm::Finger2:
    case BaseForm::Pinch12:
    case BaseForm::Pinch12Open:
    case BaseForm::Cee12:
    case BaseForm::Cee12Open:
      return {true, false, false, false};
    case BaseForm::Finger23:
    case BaseForm::Finger23Spread:
      return {true, true, false, false};
    case BaseForm::FlatHand:
    case BaseForm::Finger2345:
    case BaseForm::PinchAll:
    case BaseForm::CeeAll:
      return {true, true, true, true};
  }
  return {};
}

// Mean angle between neighbouring fingers of a set (next minus previous
// spread, degrees): > 0 apart, < 0 converging. NaN for fewer than two.
double meanSeparation(const JointAngles& a, const std::array<bool, kFingerCount>& set) {
  double sum = 0;
  int pairs = 0;
  int prev = -1;
  for (int f = 0; f < kFingerCount; ++f) {
    if (!set[static_cast<std::size_t>(f)]) continue;
    if (prev >= 0) {
      sum += toDegrees(a.fingers[static_cast<std::size_t>(f)].mcp_spread -
                       a.fingers[static_cast<std::size_t>(prev)].mcp_spread);
      ++pairs;
    }
    prev = f;
  }
  return pairs ? sum / pairs : std::numeric_limits<double>::quiet_NaN();
}

std::string gesturalBend(FingerShape actual, FingerShape w) {
  switch (w) {
    case FingerShape::Straight:
      return "straight";
    case FingerShape::Bent:
      return "bent";
    case FingerShape::Hooked:
      return "hooked";
    case FingerShape::DoubleBent:
      return actual == FingerShape::Round ? "round" : "dblbent";
    case FingerShape::DoubleHooked:
    case FingerShape::Closed:
      return "dblhooked";
    case FingerShape::Round:
      return "round";
  }
  return {};
}

}  // namespace

const FeatureMargin* Notation::closest(std::string_view unit) const {
  const FeatureMargin* best = nullptr;
  for (const FeatureMargin& m : margins)
    if (m.unit == unit && (!best || m.margin < best->margin)) best = &m;
  return best;
}

Notation notate(const HandModel& model, const HandshapeControls& controls,
                const NotationSettings& s) {
  Notation n;
  const JointAngles angles = jointAngles(model, controls);
  HandPose pose;
  forwardKinematics(model, angles, pose);
  const HandCapsules caps = handCapsules(model, pose, s.capsules);
  n.slpaa = classify(angles, s.classes);

  // Fingers.
  for (Finger f : kFingers) {
    const auto& c = n.slpaa.fingers[index(f)];
    n.shapes[index(f)] = shapeOf(c[0], c[1]);
    const FingerJoints& j = angles.finger(f);
    n.margins.push_back(
        jointMargin(std::string(name(f)) + ".mcp", toDegrees(j.mcp_bend), s.classes.finger_mcp));
    n.margins.push_back(
        jointMargin(std::string(name(f)) + ".pip", toDegrees(j.pip), s.classes.finger_pip));
  }
  auto shape = [&](int f) { return n.shapes[static_cast<std::size_t>(f)]; };
  std::array<bool, kFingerCount> open{};  // not folded into the fist
  for (int f = 0; f < kFingerCount; ++f)
    open[static_cast<std::size_t>(f)] = shape(f) != FingerShape::Closed;

  // Thumb.
  const double theta = toDegrees(angles.thumb.cmc_bend);
  const double phi = toDegrees(angles.thumb.cmc_spread);
  n.margins.push_back(boundary("thumb.opposed", theta, s.classes.thumb_opposed_bend_deg, "opposed",
                               "not opposed", "deg"));
  if (theta < s.classes.thumb_opposed_bend_deg)  // lateral or alongside only when not opposed
    n.margins.push_back(boundary("thumb.lateral", phi, s.classes.thumb_lateral_spread_deg,
                                 "lateral", "alongside", "deg"));
  const double across =
      pose.landmarks[index(Landmark::IndexMcp)].y() - pose.landmarks[index(Landmark::ThumbTip)].y();
  n.margins.push_back(boundary("thumb.across", across, s.across_mm, "across", "radial", "mm"));
  const double free_gap = thumbGap(caps, {}, true);
  n.margins.push_back(boundary("thumb.free", free_gap, s.free_gap_mm, "free", "resting", "mm"));
  const bool opposed = n.slpaa.thumb == ThumbOpposition::Opposed;
  const bool lateral = n.slpaa.thumb == ThumbOpposition::Lateral;
  const bool is_across = !lateral && across >= s.across_mm && free_gap <= s.free_gap_mm;

  // Thumb combinations: pinch (tips touch) and cee (an opening).
  const double gap_index = tipGap(pose, caps, Finger::Index);
  const double gap_middle = tipGap(pose, caps, Finger::Middle);
  n.margins.push_back(
      boundary("pinch.index", gap_index, s.touch_gap_mm, "apart", "touching", "mm"));
  if (gap_index <= s.touch_gap_mm)  // the middle decides only between the pinches
    n.margins.push_back(
        boundary("pinch.middle", gap_middle, s.touch_gap_mm, "apart", "touching", "mm"));
  int others_open = 0, others_curved = 0;
  for (int f = 1; f < kFingerCount; ++f) {
    others_open += open[static_cast<std::size_t>(f)] ? 1 : 0;
    others_curved += curved(shape(f)) ? 1 : 0;
  }
  HamNoSysHandshape& h = n.hamnosys;
  bool combination = false;
  if (gap_index <= s.touch_gap_mm) {
    combination = true;
    h.base = gap_middle <= s.touch_gap_mm
                 ? BaseForm::PinchAll
                 : (others_open >= 2 ? BaseForm::Pinch12Open : BaseForm::Pinch12);
  } else if (opposed && gap_index <= s.cee_max_gap_mm && curved(shape(0))) {
    // A cee's thumb faces the fingertips; resting on the other fingers or
    // the palm it is not a cee (curved 1: the thumb lies on the middle finger).
    const double others_gap = thumbGap(caps, {Part::IndexProximal}, true);
    n.margins.push_back(
        boundary("cee.thumb_free", others_gap, s.free_gap_mm, "free", "resting", "mm"));
    n.margins.push_back(boundary("cee.opening", gap_index, s.cee_max_gap_mm, "apart", "cee", "mm"));
    if (others_gap > s.free_gap_mm) {
      combination = true;
      h.base = others_curved >= 2 ? BaseForm::CeeAll
                                  : (others_open >= 2 ? BaseForm::Cee12Open : BaseForm::Cee12);
    }
  }

  std::array<bool, kFingerCount> selected{};
  FingerShape main = FingerShape::Straight;
  if (!combination) {
    // The open base that needs the fewest exceptions (docs/notation.md,
    // "Base form"): a finger the base leaves unselected costs nothing when
    // closed, half when folded at both joints (written double-bent or
    // double-hooked: loosely curled), one otherwise; a selected finger
    // costs one when its shape is not the base's modifier. Ties go to the
    // base with more fingers. Costs count in halves.
    auto mainShape = [&](const std::array<bool, kFingerCount>& sel_set) {
      std::array<int, 7> count{};
      int first = -1;
      for (int f = 0; f < kFingerCount; ++f)
        if (sel_set[static_cast<std::size_t>(f)] && open[static_cast<std::size_t>(f)]) {
          ++count[static_cast<std::size_t>(written(shape(f)))];
          if (first < 0) first = f;
        }
      if (first < 0) return FingerShape::Straight;
      FingerShape m = written(shape(first));
      for (std::size_t k = 0; k < count.size(); ++k)
        if (count[k] > count[static_cast<std::size_t>(m)]) m = static_cast<FingerShape>(k);
      return m;
    };
    int best_cost = 1000;
    const BaseSet* best = nullptr;
    for (const BaseSet& b : kOpenBases) {
      const FingerShape m = mainShape(b.fingers);
      int cost = 0;
      for (int f = 0; f < kFingerCount; ++f) {
        const FingerShape w = written(shape(f));
        if (b.fingers[static_cast<std::size_t>(f)]) {
          // A closed finger under double-hooked needs no exception but is
          // not what the base selects: half.
          if (m == FingerShape::DoubleHooked && w == FingerShape::Closed)
            cost += 1;
          else
            cost += w == m ? 0 : 2;
        } else if (w != FingerShape::Closed) {
          const bool folded = w == FingerShape::DoubleBent || w == FingerShape::DoubleHooked;
          cost += folded ? 1 : 2;
        }
      }
      if (cost <= best_cost) {
        best_cost = cost;
        best = &b;
      }
    }
    selected = best->fingers;
    h.base = best->together;
    main = mainShape(selected);
    if (best->together != best->spread) {
      // Spread among the fingers the modifier describes: an exception (6's
      // folded pinky) does not close a spread hand.
      std::array<bool, kFingerCount> described{};
      for (std::size_t f = 0; f < kFingerCount; ++f)
        described[f] = selected[f] && written(n.shapes[f]) == main;
      int count = 0;
      for (bool d : described) count += d ? 1 : 0;
      const double sep = meanSeparation(angles, count >= 2 ? described : selected);
      n.margins.push_back(boundary("spread", sep, s.spread_deg, "spread", "together", "deg"));
      if (sep >= s.spread_deg) h.base = best->spread;
    }
    h.fingers = main;

    // Out to the side; opposed and free in front of the palm; lying across
    // the hand; else alongside the index (docs/notation.md, "Thumb").
    if (lateral)
      h.thumb = ThumbModifier::Out;
    else if (opposed && free_gap > s.free_gap_mm)
      h.thumb = ThumbModifier::Open;
    else if (is_across)
      h.thumb = ThumbModifier::Across;
    // The thumb over the closed fingers is what finger2 and finger23 imply.
    const bool thumb_over_default = h.base == BaseForm::Finger2 || h.base == BaseForm::Finger23 ||
                                    h.base == BaseForm::Finger23Spread;
    if (thumb_over_default && h.thumb == ThumbModifier::Across) h.thumb = ThumbModifier::None;
  } else {
    selected = selectedBy(h.base);
  }

  // Exceptions: fingers that depart from what the form implies.
  const bool all_implied = h.base == BaseForm::PinchAll || h.base == BaseForm::CeeAll;
  const bool others_straight = h.base == BaseForm::Pinch12Open || h.base == BaseForm::Cee12Open;
  if (!all_implied) {
    for (int f = 0; f < kFingerCount; ++f) {
      const std::size_t fi = static_cast<std::size_t>(f);
      if (combination && selected[fi]) continue;  // the form gives their shape
      const FingerShape w = written(shape(f));
      FingerShape implied = FingerShape::Closed;
      if (selected[fi])
        implied = main;
      else if (others_straight)
        implied = FingerShape::Straight;
      const bool same =
          w == implied || (implied == FingerShape::DoubleHooked && w == FingerShape::Closed);
      if (!same)
        h.exceptions.push_back(
            {kFingers[fi], w == FingerShape::Closed ? FingerShape::DoubleHooked : w});
    }
  }

  // Gestural SiGML.
  HandConfig& g = n.handconfig;
  g.handshape = h.base == BaseForm::FlatHand ? "flat" : std::string(name(h.base));
  if (h.thumb == ThumbModifier::Out) g.thumbpos = "out";
  if (h.thumb == ThumbModifier::Across) g.thumbpos = "across";
  if (h.thumb == ThumbModifier::Open) g.thumbpos = "opposed";
  if (h.fingers != FingerShape::Straight) {
    FingerShape actual = h.fingers;
    for (int f = 0; f < kFingerCount; ++f)
      if (selected[static_cast<std::size_t>(f)] && written(shape(f)) == h.fingers) {
        actual = shape(f);
        break;
      }
    g.mainbend = gesturalBend(actual, h.fingers);
  }
  for (const FingerException& e : h.exceptions)
    g.bend[index(e.finger) + 1] = gesturalBend(n.shapes[index(e.finger)], e.shape);
  if (h.base == BaseForm::Cee12 || h.base == BaseForm::Cee12Open || h.base == BaseForm::CeeAll) {
    g.ceeopening = gap_index < s.cee_tight_mm ? "tight" : "slack";
    n.margins.push_back(boundary("ceeopening", gap_index, s.cee_tight_mm, "slack", "tight", "mm"));
  }

  // ASL-LEX 2.0: selected fingers are those neither fully flexed nor fully
  // extended, else the extended ones (its coding key; docs/notation.md).
  std::array<bool, kFingerCount> sel{};
  bool any_partial = false;
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerShape sh = shape(f);
    any_partial |= sh != FingerShape::Straight && sh != FingerShape::Closed;
  }
  for (int f = 0; f < kFingerCount; ++f) {
    const FingerShape sh = shape(f);
    sel[static_cast<std::size_t>(f)] =
        any_partial ? (sh != FingerShape::Straight && sh != FingerShape::Closed)
                    : sh == FingerShape::Straight;
  }
  AslLexFeatures& a = n.asl_lex;
  constexpr std::array<char, kFingerCount> letters = {'i', 'm', 'r', 'p'};
  int sel_count = 0, first_sel = -1;
  for (int f = 0; f < kFingerCount; ++f)
    if (sel[static_cast<std::size_t>(f)]) {
      a.selected_fingers += letters[static_cast<std::size_t>(f)];
      ++sel_count;
      if (first_sel < 0) first_sel = f;
    }
  if (sel_count == 0)
    a.selected_fingers = (lateral || (!is_across && free_gap > s.free_gap_mm)) ? "t" : "imrp";
  const double crossing =
      toDegrees(angles.finger(Finger::Middle).mcp_spread - angles.finger(Finger::Index).mcp_spread);
  bool stacked = sel_count >= 2;
  double prev_mcp = -1e9;
  for (int f = 0; f < kFingerCount; ++f) {
    if (!sel[static_cast<std::size_t>(f)]) continue;
    const double mcp = toDegrees(angles.fingers[static_cast<std::size_t>(f)].mcp_bend);
    if (prev_mcp > -1e8 && mcp < prev_mcp + s.stacked_step_deg) stacked = false;
    prev_mcp = mcp;
  }
  if (open[0] && open[1] && crossing <= s.crossed_deg) {
    a.flexion = "Crossed";
  } else if (stacked) {
    a.flexion = "Stacked";
  } else if (first_sel < 0) {
    a.flexion = "FullyClosed";
  } else {
    switch (shape(first_sel)) {
      case FingerShape::Straight:
        a.flexion = "FullyOpen";
        break;
      case FingerShape::Bent:
        a.flexion = "Flat";
        break;
      case FingerShape::Round:
      case FingerShape::DoubleBent:
        a.flexion = "Curved";
        break;
      case FingerShape::Hooked:
      case FingerShape::DoubleHooked:
        a.flexion = "Bent";
        break;
      case FingerShape::Closed:
        a.flexion = "FullyClosed";
        break;
    }
  }
  if (open[0] && open[1])
    n.margins.push_back(
        boundary("crossed", crossing, s.crossed_deg, "not crossed", "crossed", "deg"));
  const double sel_sep = meanSeparation(angles, sel);
  a.spread = sel_count >= 2 && sel_sep >= s.spread_deg;
  if (sel_count >= 2)
    n.margins.push_back(boundary("asl_lex.spread", sel_sep, s.spread_deg, "1", "0", "deg"));
  a.thumb_position = is_across ? "Closed" : "Open";
  double contact_gap = std::numeric_limits<double>::infinity();
  for (int f = 0; f < kFingerCount; ++f) {
    if (!sel[static_cast<std::size_t>(f)]) continue;
    for (int k = 0; k < 3; ++k) {
      const Part p = static_cast<Part>(3 + 3 * f + k);
      contact_gap = std::min({contact_gap, surfaceGap(caps, Part::ThumbDistal, p),
                              surfaceGap(caps, Part::ThumbProximal, p)});
    }
  }
  a.thumb_contact = contact_gap <= s.touch_gap_mm;
  if (std::isfinite(contact_gap))
    n.margins.push_back(
        boundary("thumb.contact", contact_gap, s.touch_gap_mm, "apart", "touching", "mm"));
  return n;
}

ordered_json toJson(const Notation& n, std::string_view shape_name) {
  ordered_json j;
  j["format"] = kNotationFormat;
  if (!shape_name.empty()) j["name"] = shape_name;
  const HamNoSysHandshape& h = n.hamnosys;
  ordered_json ham;
  ham["base"] = symbolName(h.base);
  ham["thumb"] =
      h.thumb == ThumbModifier::None ? ordered_json(nullptr) : ordered_json(symbolName(h.thumb));
  ham["fingers"] = h.fingers == FingerShape::Straight ? ordered_json(nullptr)
                                                      : ordered_json(symbolName(h.fingers));
  ordered_json ex = ordered_json::array();
  for (const FingerException& e : h.exceptions)
    ex.push_back({{"finger", name(e.finger)},
                  {"symbol", symbolName(e.finger)},
                  {"shape", symbolName(e.shape)}});
  ham["exceptions"] = std::move(ex);
  ordered_json syms = ordered_json::array();
  ordered_json cps = ordered_json::array();
  for (std::string_view sname : symbols(h)) {
    syms.push_back(sname);
    for (const HamNoSysSymbol& sym : hamNoSysSymbols())
      if (sym.name == sname) {
        char buf[16];
        std::snprintf(buf, sizeof buf, "U+%04X", static_cast<unsigned>(sym.code_point));
        cps.push_back(buf);
        break;
      }
  }
  ham["symbols"] = std::move(syms);
  ham["code_points"] = std::move(cps);
  ham["unicode"] = hamNoSysText(h);
  j["hamnosys"] = std::move(ham);

  ordered_json sigml;
  sigml["hamnosys_manual"] = sigmlManual(h);
  ordered_json hc;
  const HandConfig& g = n.handconfig;
  hc["handshape"] = g.handshape;
  if (!g.thumbpos.empty()) hc["thumbpos"] = g.thumbpos;
  if (!g.mainbend.empty()) hc["mainbend"] = g.mainbend;
  for (std::size_t d = 0; d < g.bend.size(); ++d)
    if (!g.bend[d].empty()) hc["bend" + std::to_string(d + 1)] = g.bend[d];
  if (!g.ceeopening.empty()) hc["ceeopening"] = g.ceeopening;
  sigml["handconfig"] = std::move(hc);
  j["sigml"] = std::move(sigml);

  ordered_json ph;
  ordered_json al;
  al["selected_fingers"] = n.asl_lex.selected_fingers;
  al["flexion"] = n.asl_lex.flexion;
  al["spread"] = n.asl_lex.spread ? 1 : 0;
  al["thumb_position"] = n.asl_lex.thumb_position;
  al["thumb_contact"] = n.asl_lex.thumb_contact ? 1 : 0;
  ph["asl_lex"] = std::move(al);
  ordered_json sl;
  sl["thumb"] = std::string(1, letter(n.slpaa.thumb));
  for (Finger f : kFingers) {
    const auto& c = n.slpaa.fingers[index(f)];
    sl[std::string(name(f))] = joinLetter(c[0]) + "-" + joinLetter(c[1]) + "-" + joinLetter(c[2]);
  }
  ph["slpaa"] = std::move(sl);
  ordered_json shapes;
  for (Finger f : kFingers) shapes[std::string(name(f))] = name(n.shapes[index(f)]);
  ph["finger_shapes"] = std::move(shapes);
  j["phonology"] = std::move(ph);

  ordered_json ms = ordered_json::array();
  for (const FeatureMargin& m : n.margins) {
    auto round2 = [](double v) { return std::round(v * 100.0) / 100.0; };
    ms.push_back({{"feature", m.feature},
                  {"value", m.value},
                  {"alternative", m.alternative},
                  {"measure", round2(m.measure)},
                  {"threshold", m.threshold},
                  {"margin", round2(m.margin)},
                  {"unit", m.unit}});
  }
  j["margins"] = std::move(ms);
  return j;
}

std::string humanText(const Notation& n, std::string_view shape_name) {
  std::string out;
  auto fixed = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return std::string(buf);
  };
  if (!shape_name.empty()) out += std::string(shape_name) + "\n";
  out += "  HamNoSys: " + hamNoSysText(n.hamnosys) + "  ";
  bool first = true;
  for (std::string_view s : symbols(n.hamnosys)) {
    out += (first ? "" : " ") + std::string(s);
    first = false;
  }
  out += "\n  SiGML handconfig: " + handConfigText(n.handconfig);
  const AslLexFeatures& a = n.asl_lex;
  out += "\n  ASL-LEX: selected " + a.selected_fingers + ", flexion " + a.flexion + ", spread " +
         (a.spread ? "1" : "0") + ", thumb " + a.thumb_position + ", thumb contact " +
         (a.thumb_contact ? "1" : "0");
  out += "\n  SLPAA: " + std::string(1, letter(n.slpaa.thumb));
  for (Finger f : kFingers) {
    const auto& c = n.slpaa.fingers[index(f)];
    out += "; " + joinLetter(c[0]) + joinLetter(c[1]) + joinLetter(c[2]);
  }
  for (std::string_view unit : {"deg", "mm"})
    if (const FeatureMargin* m = n.closest(unit))
      out += "\n  closest boundary (" + std::string(unit) + "): " + m->feature + " is " + m->value +
             ", " + fixed(m->margin) + " " + std::string(unit) + " from " + m->alternative;
  out += '\n';
  return out;
}

std::string handConfigText(const HandConfig& c) {
  std::string out = "handshape=" + c.handshape;
  if (!c.thumbpos.empty()) out += " thumbpos=" + c.thumbpos;
  if (!c.mainbend.empty()) out += " mainbend=" + c.mainbend;
  for (std::size_t d = 0; d < c.bend.size(); ++d)
    if (!c.bend[d].empty()) out += " bend" + std::to_string(d + 1) + "=" + c.bend[d];
  if (!c.ceeopening.empty()) out += " ceeopening=" + c.ceeopening;
  return out;
}

}  // namespace handshape
