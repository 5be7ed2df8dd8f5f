#include "handshape/formats/handshape_sequence.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/tolerances.h"
#include <algorithm>
#include <cmath>
#include <map>

namespace handshape {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using testing::kAngleExactDeg;

// A tiny stand-in for the handshape library: "fist" and "flat".
Result<Handshape> testLibrary(std::string_view name) {
  Handshape h;
  h.name = std::string(name);
  if (name == "flat") return h;
  if (name == "sideways") {  // an oriented entry, as the library's H (right hand)
    h.orientation = makeOrientation(Vec3::UnitX(), Vec3::UnitZ()).value();
    return h;
  }
  if (name == "fist") {
    for (Finger f : kFingers) h.controls.finger(f).bend = 200;
    h.controls.thumb.bend = 60;
    return h;
  }
  return Error{"not in the library"};
}

json sequenceJson() {
  return {{"format", "handshape-sequence/1"},
          {"name", "open-close"},
          {"keys",
           {{{"time", 0.0}, {"handshape", "flat"}},
            {{"time", 0.5}, {"handshape", {{"index", {{"bend", 90}, {"hook", 30}}}}}},
            {{"time", 1.25}, {"handshape", "fist"}}}}};
}

std::string errorOf(const json& value, const HandshapeResolver& resolver = testLibrary) {
  Result<HandshapeSequence> r = handshapeSequenceFromJson(value, resolver);
  EXPECT_FALSE(r.ok());
  return r.ok() ? std::string() : r.error();
}

TEST(HandshapeSequence, ParsesInlineAndNamedKeys) {
  Result<HandshapeSequence> r = handshapeSequenceFromJson(sequenceJson(), testLibrary);
  ASSERT_TRUE(r.ok()) << r.error();
  const HandshapeSequence& seq = r.value();
  EXPECT_EQ(seq.name, "open-close");
  EXPECT_EQ(seq.side, Side::Right);
  EXPECT_EQ(seq.interpolation, Interpolation::Linear);
  ASSERT_EQ(seq.keys.size(), 3u);
  EXPECT_EQ(seq.keys[0].reference, "flat");
  EXPECT_EQ(seq.keys[1].reference, "");
  EXPECT_EQ(seq.keys[1].handshape.controls.finger(Finger::Index).bend, 90);
  EXPECT_EQ(seq.keys[2].handshape.controls.finger(Finger::Ring).bend, 200);
  EXPECT_DOUBLE_EQ(seq.duration(), 1.25);
}

TEST(HandshapeSequence, CanonicalJsonRoundTrips) {
  json j = sequenceJson();
  j["hand"] = "left";
  j["interpolation"] = "smooth";
  Result<HandshapeSequence> r = handshapeSequenceFromJson(j, testLibrary);
  ASSERT_TRUE(r.ok()) << r.error();
  const json written = toJson(r.value());
  EXPECT_EQ(written["keys"][0]["handshape"], "flat") << "a named key stays a name";
  Result<HandshapeSequence> back = parseHandshapeSequence(written.dump(), testLibrary);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back.value().side, Side::Left);
  EXPECT_EQ(back.value().interpolation, Interpolation::Smooth);
  ASSERT_EQ(back.value().keys.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.value().keys[i].time, r.value().keys[i].time);
    EXPECT_EQ(back.value().keys[i].handshape.controls, r.value().keys[i].handshape.controls);
    EXPECT_EQ(back.value().keys[i].handshape.side, Side::Left);
  }
}

TEST(HandshapeSequence, NamesNeedAResolver) {
  EXPECT_THAT(errorOf(sequenceJson(), {}),
              HasSubstr("keys[0].handshape: \"flat\" is a name, but no handshape library"));
  json j = sequenceJson();
  j["keys"][2]["handshape"] = "w";
  EXPECT_THAT(errorOf(j), HasSubstr("keys[2].handshape: \"w\": not in the library"));
}

TEST(HandshapeSequence, InvalidTimesAreErrors) {
  json j = sequenceJson();
  j["keys"][2]["time"] = 0.5;
  EXPECT_THAT(errorOf(j), HasSubstr("keys[2].time: 0.500000 s is not after the previous key's"));
  j = sequenceJson();
  j["keys"][1]["time"] = 0.0;
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].time"));
  j = sequenceJson();
  j["keys"][0]["time"] = -0.1;
  EXPECT_THAT(errorOf(j), HasSubstr("keys[0].time: must be >= 0"));
  j = sequenceJson();
  j["keys"][0]["time"] = std::nan("");
  EXPECT_THAT(errorOf(j), HasSubstr("keys[0].time: not a finite number"));
  j = sequenceJson();
  j["keys"][1]["time"] = "0.5";
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].time: expected a number (seconds), got string"));
  j = sequenceJson();
  j["keys"][1].erase("time");
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].time: missing"));
}

TEST(HandshapeSequence, StructuralErrors) {
  json j = sequenceJson();
  j["keys"] = json::array();
  EXPECT_THAT(errorOf(j), HasSubstr("keys: no keys"));
  j.erase("keys");
  EXPECT_THAT(errorOf(j), HasSubstr("keys: missing"));
  j = sequenceJson();
  j.erase("format");
  EXPECT_THAT(errorOf(j), HasSubstr("format: missing"));
  j = sequenceJson();
  j["format"] = "handshape/1";
  EXPECT_THAT(errorOf(j), HasSubstr("format: unsupported"));
  j = sequenceJson();
  j["fps"] = 30;
  EXPECT_THAT(errorOf(j), HasSubstr("fps: unknown field"));
  j = sequenceJson();
  j["interpolation"] = "cubic";
  EXPECT_THAT(
      errorOf(j),
      HasSubstr("interpolation: expected \"linear\", \"smooth\", \"step\" or \"monotone\""));
  j = sequenceJson();
  j["keys"][1]["handshape"]["index"]["bend"] = "ninety";
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].handshape.index.bend: expected a number"));
  j = sequenceJson();
  j["keys"][1]["handshape"]["hand"] = "left";
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].handshape.hand: \"left\" differs"));
  j = sequenceJson();
  j["keys"][1]["handshape"] = 3;
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].handshape: expected a handshape/1 object or a name"));
  j = sequenceJson();
  j["keys"][1]["speed"] = 1;
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].speed: unknown field"));
  Result<HandshapeSequence> truncated = parseHandshapeSequence(R"({"format": "handshape-seq)");
  ASSERT_FALSE(truncated.ok());
  EXPECT_THAT(truncated.error(), HasSubstr("invalid JSON at byte"));
}

HandshapeSequence twoKeys(Interpolation interpolation) {
  HandshapeSequence seq;
  seq.interpolation = interpolation;
  SequenceKey a, b;
  a.time = 1.0;
  b.time = 3.0;
  a.handshape.controls.finger(Finger::Index).bend = 10;
  b.handshape.controls.finger(Finger::Index).bend = 300;  // clamps to 90 + 120 = 210
  b.handshape.controls.finger(Finger::Middle).hook = 60;
  b.handshape.controls.thumb.spread = 90;
  seq.keys = {a, b};
  return seq;
}

TEST(HandshapeSequenceSampling, LinearInterpolatesClampedControls) {
  const HandModel& model = HandModel::standard();
  const HandshapeSequence seq = twoKeys(Interpolation::Linear);
  // Before the first key and after the last the nearest key holds.
  EXPECT_NEAR(sampleControls(model, seq, 0.0).finger(Finger::Index).bend, 10, kAngleExactDeg);
  EXPECT_NEAR(sampleControls(model, seq, 9.0).finger(Finger::Index).bend, 210, kAngleExactDeg);
  // Halfway between the clamped key values, not the asked 300.
  const HandshapeControls mid = sampleControls(model, seq, 2.0);
  EXPECT_NEAR(mid.finger(Finger::Index).bend, (10 + 210) / 2.0, kAngleExactDeg);
  EXPECT_NEAR(mid.finger(Finger::Middle).hook, 30, kAngleExactDeg);
  EXPECT_NEAR(mid.thumb.spread, (10 + 90) / 2.0, kAngleExactDeg);
  EXPECT_NEAR(sampleControls(model, seq, 1.5).finger(Finger::Index).bend, 10 + 0.25 * 200,
              kAngleExactDeg);
}

TEST(HandshapeSequenceSampling, SmoothAndStep) {
  const HandModel& model = HandModel::standard();
  const HandshapeSequence smooth = twoKeys(Interpolation::Smooth);
  // u = 0.25 → 3u² - 2u³ = 0.15625
  EXPECT_NEAR(sampleControls(model, smooth, 1.5).finger(Finger::Index).bend, 10 + 0.15625 * 200,
              kAngleExactDeg);
  EXPECT_NEAR(sampleControls(model, smooth, 2.0).finger(Finger::Index).bend, 110, kAngleExactDeg);
  const HandshapeSequence step = twoKeys(Interpolation::Step);
  EXPECT_NEAR(sampleControls(model, step, 2.99).finger(Finger::Index).bend, 10, kAngleExactDeg);
  EXPECT_NEAR(sampleControls(model, step, 3.0).finger(Finger::Index).bend, 210, kAngleExactDeg);
}

// Monotone: a waypoint between two holds is passed without stopping (the
// velocity is continuous and non-zero there), holds stay exactly still, and
// no control leaves the range of its neighbouring keys (no overshoot, so no
// reversal the keys do not ask for).
TEST(HandshapeSequenceSampling, MonotoneIsC1ThroughWaypointsAndNeverOvershoots) {
  const HandModel& model = HandModel::standard();
  HandshapeSequence seq;
  seq.interpolation = Interpolation::Monotone;
  const double times[] = {0.0, 0.1, 0.2, 0.3, 0.4};
  const double bends[] = {0.0, 0.0, 40.0, 160.0, 160.0};  // hold, waypoint, hold
  const double hooks[] = {0.0, 0.0, 60.0, 20.0, 20.0};    // turns at the waypoint
  for (int i = 0; i < 5; ++i) {
    SequenceKey k;
    k.time = times[i];
    k.handshape.controls.finger(Finger::Index).bend = bends[i];
    k.handshape.controls.finger(Finger::Index).hook = hooks[i];
    seq.keys.push_back(k);
  }
  const auto bend = [&](double t) {
    return sampleControls(model, seq, t).finger(Finger::Index).bend;
  };
  const auto hook = [&](double t) {
    return sampleControls(model, seq, t).finger(Finger::Index).hook;
  };
  const double dt = 1e-6;
  // Holds: still.
  EXPECT_NEAR(bend(0.05), 0.0, kAngleExactDeg);
  EXPECT_NEAR(bend(0.35), 160.0, kAngleExactDeg);
  // The waypoint: the key value, velocity the same from both sides and not zero.
  EXPECT_NEAR(bend(0.2), 40.0, kAngleExactDeg);
  const double v_left = (bend(0.2) - bend(0.2 - dt)) / dt;
  const double v_right = (bend(0.2 + dt) - bend(0.2)) / dt;
  EXPECT_GT(v_left, 100.0);
  EXPECT_NEAR(v_left, v_right, 1e-2 * v_left);
  // Zero velocity entering and leaving the holds (C1 with the still keys): a
  // one-sided difference over dt sees only the acceleration's dt/2 × ~10^4
  // deg/s², against the > 100 deg/s of the moving key.
  const double still = 0.1;  // deg/s
  EXPECT_NEAR((bend(0.1 + dt) - bend(0.1)) / dt, 0.0, still);
  EXPECT_NEAR((bend(0.3) - bend(0.3 - dt)) / dt, 0.0, still);
  // A control that turns at the waypoint stops there, and every segment stays
  // between its keys: no overshoot.
  EXPECT_NEAR((hook(0.2 + dt) - hook(0.2)) / dt, 0.0, still);
  for (double t = 0.0; t <= 0.4; t += 0.001) {
    const auto seg = static_cast<std::size_t>(std::min(3.0, std::floor(t / 0.1)));
    for (const auto& [value, keys] : {std::pair{bend(t), bends}, std::pair{hook(t), hooks}}) {
      EXPECT_GE(value, std::min(keys[seg], keys[seg + 1]) - kAngleExactDeg) << t;
      EXPECT_LE(value, std::max(keys[seg], keys[seg + 1]) + kAngleExactDeg) << t;
    }
  }
  // Round trip of the name.
  Result<HandshapeSequence> back = handshapeSequenceFromJson(toJson(seq));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back.value().interpolation, Interpolation::Monotone);
}

// Interpolating controls keeps the §4 correlations at every instant: a blend
// of "bent" (bend 210) and "hooked" (hook 120) has PIP = max(bend part, hook
// part) and DIP = 2/3 hook, which blending the keys' joint angles would not
// (both keys have PIP 120, so a joint-angle blend would keep PIP at 120).
TEST(HandshapeSequenceSampling, CorrelationsHoldBetweenKeys) {
  const HandModel& model = HandModel::standard();
  HandshapeSequence seq;
  SequenceKey a, b;
  a.time = 0;
  b.time = 1;
  a.handshape.controls.finger(Finger::Ring).bend = 210;
  b.handshape.controls.finger(Finger::Ring).hook = 120;
  seq.keys = {a, b};
  const JointAngles mid = jointAngles(model, sampleControls(model, seq, 0.5));
  const FingerJoints& ring = mid.finger(Finger::Ring);
  EXPECT_NEAR(toDegrees(ring.pip), 60, kAngleExactDeg);  // max(105 - 90, 60)
  EXPECT_NEAR(toDegrees(ring.dip), 40, kAngleExactDeg);  // 2/3 of the hook
  EXPECT_NEAR(toDegrees(ring.mcp_bend), 90, kAngleExactDeg);
}

TEST(HandshapeSequenceSampling, AnimationTimesHitEveryKeyExactly) {
  HandshapeSequence seq = twoKeys(Interpolation::Linear);
  seq.keys[0].time = 0.3335;  // 0.17 ms after the grid's 10/30 s: replaces it
  seq.keys[1].time = 1.0;
  const std::vector<double> t = animationTimes(seq, 30);
  ASSERT_EQ(t.size(), 31u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.0);
  EXPECT_EQ(t[10], 0.3335);
  for (std::size_t i = 1; i < t.size(); ++i) EXPECT_GT(t[i], t[i - 1]);

  seq.keys[0].time = 0.35;  // between grid samples: added
  const std::vector<double> u = animationTimes(seq, 30);
  EXPECT_EQ(u.size(), 32u);
  EXPECT_NE(std::find(u.begin(), u.end(), 0.35), u.end());

  HandshapeSequence one;
  one.keys.resize(1);
  EXPECT_EQ(animationTimes(one, 30), std::vector<double>{0.0});
}

// The merge as first written (a key test by a scan of every key per sample,
// quadratic in keys): the reference the linear merge must agree with.
std::vector<double> referenceAnimationTimes(const HandshapeSequence& seq, double fps) {
  std::vector<double> times;
  for (int i = 0;; ++i) {
    const double t = i / fps;
    if (t > seq.duration()) break;
    times.push_back(t);
  }
  for (const SequenceKey& k : seq.keys) times.push_back(k.time);
  std::sort(times.begin(), times.end());
  auto is_key = [&](double t) {
    return std::any_of(seq.keys.begin(), seq.keys.end(),
                       [t](const SequenceKey& k) { return k.time == t; });
  };
  std::vector<double> merged;
  for (double t : times) {
    if (!merged.empty() && t - merged.back() < 1e-3) {
      if (is_key(t) && is_key(merged.back())) {
        if (t > merged.back()) merged.push_back(t);
      } else if (is_key(t)) {
        merged.back() = t;
      }
      continue;
    }
    merged.push_back(t);
  }
  if (merged.front() != 0.0) merged.insert(merged.begin(), 0.0);
  return merged;
}

TEST(HandshapeSequenceSampling, AnimationTimesAgreeWithTheQuadraticReference) {
  // Keys on the grid, just off it (within and beyond 1 ms), in clusters
  // closer than 1 ms, and at 0.
  HandshapeSequence seq;
  double t = 0;
  for (int i = 0; i < 400; ++i) {
    seq.keys.push_back({t, {}, {}});
    const double steps[] = {1.0 / 30, 0.0004, 0.0011, 0.05, 1.0 / 60, 0.0002};
    t += steps[i % 6];
  }
  for (double fps : {30.0, 24.0, 60.0, 1000.0})
    EXPECT_EQ(animationTimes(seq, fps), referenceAnimationTimes(seq, fps)) << fps << " fps";
}

TEST(HandshapeSequenceLimits, KeysTimesAndAnimationSizeAreBounded) {
  json late = sequenceJson();
  late["keys"][2]["time"] = 3600.5;
  EXPECT_THAT(errorOf(late), HasSubstr("keys[2].time: 3600.5 s is beyond the limit of 3600 s"));
  late["keys"][2]["time"] = 1e308;
  EXPECT_THAT(errorOf(late), HasSubstr("beyond the limit"));
  json many = {{"format", "handshape-sequence/1"}, {"keys", json::array()}};
  for (std::size_t i = 0; i <= kMaxSequenceKeys; ++i)
    many["keys"].push_back({{"time", static_cast<double>(i) * 0.01}, {"handshape", "flat"}});
  EXPECT_THAT(errorOf(many), HasSubstr("100001 keys, over the limit of 100000"));

  HandshapeSequence hour;
  hour.keys = {{0, {}, {}}, {3600, {}, {}}};
  EXPECT_TRUE(checkAnimationSize(hour, 30).ok());
  EXPECT_THAT(checkAnimationSize(hour, 1000).error(), HasSubstr("over the limit of 200000"));
  EXPECT_THAT(checkAnimationSize(hour, 1e7).error(), HasSubstr("over the limit of 1000"));
  EXPECT_FALSE(checkAnimationSize(hour, std::nan("")).ok());
  EXPECT_FALSE(checkAnimationSize(hour, 0).ok());
}

// Orientation between keys: the rotation is slerped (eased for Smooth),
// held for Step, and a key without one is in the citation form.
TEST(HandshapeSequence, OrientationIsSlerpedBetweenKeys) {
  HandshapeSequence seq;
  seq.interpolation = Interpolation::Linear;
  seq.keys.resize(2);
  seq.keys[0].time = 0;
  seq.keys[1].time = 1;
  seq.keys[1].handshape.orientation = makeOrientation(Vec3::UnitX(), Vec3::UnitZ()).value();
  const HandOrientation start = sampleOrientation(seq, -1), end = sampleOrientation(seq, 2);
  EXPECT_TRUE(start.isCitation());
  EXPECT_TRUE(end.fingers.isApprox(Vec3::UnitX(), 1e-12));
  // Fingers from up to left about the palm normal: 45 degrees at the middle.
  const HandOrientation mid = sampleOrientation(seq, 0.5);
  EXPECT_TRUE(mid.fingers.isApprox(Vec3(1, 1, 0).normalized(), 1e-12)) << mid.fingers.transpose();
  EXPECT_TRUE(mid.palm.isApprox(Vec3::UnitZ(), 1e-12));
  const HandOrientation quarter = sampleOrientation(seq, 0.25);
  EXPECT_NEAR(std::atan2(quarter.fingers.x(), quarter.fingers.y()), toRadians(22.5), 1e-12);
  seq.interpolation = Interpolation::Smooth;
  const HandOrientation eased = sampleOrientation(seq, 0.25);
  EXPECT_NEAR(std::atan2(eased.fingers.x(), eased.fingers.y()), toRadians(90 * 0.15625), 1e-12)
      << "smoothstep(0.25) = 0.15625";
  seq.interpolation = Interpolation::Step;
  EXPECT_TRUE(sampleOrientation(seq, 0.9).isCitation());
}

TEST(HandshapeForSide, MirrorsTheOrientationOnlyForTheOtherHand) {
  Handshape h;
  h.controls.finger(Finger::Index).bend = 40;
  h.orientation = makeOrientation(Vec3(1, 0, 1), Vec3::UnitY(), {.flexion = 20}).value();
  const Handshape same = handshapeForSide(h, Side::Right);
  EXPECT_EQ(same.orientation, h.orientation);
  const Handshape left = handshapeForSide(h, Side::Left);
  EXPECT_EQ(left.side, Side::Left);
  EXPECT_EQ(left.controls, h.controls);
  ASSERT_TRUE(left.orientation.has_value());
  EXPECT_EQ(*left.orientation, mirroredOrientation(*h.orientation));
  EXPECT_EQ(left.orientation->wrist, h.orientation->wrist)
      << "the wrist's angles are the hand's own";
  // Back again: mirroring twice is the identity.
  EXPECT_EQ(handshapeForSide(left, Side::Right).orientation, h.orientation);
  // Without an orientation (the citation form, symmetric) nothing to mirror.
  h.orientation.reset();
  EXPECT_FALSE(handshapeForSide(h, Side::Left).orientation.has_value());
}

// A left-hand sequence that names an oriented library entry holds it as a
// left hand does: its orientation mirrored, as `--hand left` would give.
TEST(HandshapeForSide, ALeftSequenceMirrorsTheOrientationOfANamedEntry) {
  json j = {{"format", "handshape-sequence/1"},
            {"hand", "left"},
            {"keys", {{{"time", 0.0}, {"handshape", "sideways"}}}}};
  Result<HandshapeSequence> left = handshapeSequenceFromJson(j, testLibrary);
  ASSERT_TRUE(left.ok()) << left.error();
  const Handshape right = testLibrary("sideways").value();
  const Handshape& key = left.value().keys[0].handshape;
  EXPECT_EQ(key.side, Side::Left);
  ASSERT_TRUE(key.orientation.has_value());
  EXPECT_EQ(*key.orientation, mirroredOrientation(*right.orientation));
  j["hand"] = "right";
  EXPECT_EQ(handshapeSequenceFromJson(j, testLibrary).value().keys[0].handshape.orientation,
            right.orientation);
}

TEST(HandshapeForSide, ASequenceMirrorsEveryKeyAndItsSamples) {
  HandshapeSequence seq;
  seq.keys.resize(2);
  seq.keys[1].time = 1;
  seq.keys[1].handshape.orientation = makeOrientation(Vec3::UnitX(), Vec3::UnitZ()).value();
  const HandshapeSequence left = sequenceForSide(seq, Side::Left);
  EXPECT_EQ(left.side, Side::Left);
  for (const SequenceKey& k : left.keys) EXPECT_EQ(k.handshape.side, Side::Left);
  for (double t : {0.0, 0.3, 0.5, 1.0}) {
    const HandOrientation expected = mirroredOrientation(sampleOrientation(seq, t));
    const HandOrientation got = sampleOrientation(left, t);
    EXPECT_TRUE(got.fingers.isApprox(expected.fingers, 1e-12)) << t;
    EXPECT_TRUE(got.palm.isApprox(expected.palm, 1e-12)) << t;
  }
}

TEST(HandshapeSequenceTrajectory, PositionsParseRoundTripAndInterpolate) {
  json j = sequenceJson();
  j["keys"][0]["position"] = {0, 0, 0};
  j["keys"][1]["position"] = {100, -50, 20};
  Result<HandshapeSequence> seq = handshapeSequenceFromJson(j, testLibrary);
  ASSERT_TRUE(seq.ok()) << seq.error();
  EXPECT_TRUE(seq.value().hasTrajectory());
  EXPECT_FALSE(seq.value().keys[2].position.has_value());
  const json back = toJson(seq.value());
  EXPECT_EQ(back["keys"][1]["position"], json({100.0, -50.0, 20.0}));
  EXPECT_FALSE(back["keys"][2].contains("position"));
  EXPECT_EQ(toJson(handshapeSequenceFromJson(back, testLibrary).value()), back);
  // Linear between keys; a key without a position is at the origin.
  EXPECT_TRUE(samplePosition(seq.value(), 0.25).isApprox(Vec3(50, -25, 10), 1e-12));
  EXPECT_TRUE(samplePosition(seq.value(), 0.5).isApprox(Vec3(100, -50, 20), 1e-12));
  EXPECT_TRUE(samplePosition(seq.value(), 9).isZero(0));
  HandshapeSequence smooth = seq.value();
  smooth.interpolation = Interpolation::Smooth;
  EXPECT_NEAR(samplePosition(smooth, 0.125).x(), 100 * 0.15625, 1e-9) << "smoothstep(0.25)";
  smooth.interpolation = Interpolation::Monotone;
  for (double t = 0; t <= 1.25; t += 0.01) {
    const Vec3 p = samplePosition(smooth, t);
    EXPECT_GE(p.x(), -1e-9);
    EXPECT_LE(p.x(), 100 + 1e-9) << "monotone never overshoots the keys";
  }
  // The other hand mirrors the trajectory left to right.
  const HandshapeSequence left = sequenceForSide(seq.value(), Side::Left);
  EXPECT_TRUE(left.keys[1].position->isApprox(Vec3(-100, -50, 20), 1e-12));
}

TEST(HandshapeSequenceTrajectory, OldFilesReadTheSame) {
  Result<HandshapeSequence> seq = handshapeSequenceFromJson(sequenceJson(), testLibrary);
  ASSERT_TRUE(seq.ok());
  EXPECT_FALSE(seq.value().hasTrajectory());
  for (double t : {0.0, 0.3, 1.0}) EXPECT_TRUE(samplePosition(seq.value(), t).isZero(0));
  const json written = toJson(seq.value());  // kept: a range over a temporary's member dangles
  for (const auto& k : written["keys"]) EXPECT_FALSE(k.contains("position"));
}

TEST(HandshapeSequenceTrajectory, BadPositionsAreErrorsNamingTheKey) {
  json j = sequenceJson();
  j["keys"][1]["position"] = {1, 2};
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].position: expected [x, y, z]"));
  j["keys"][1]["position"] = {1, "2", 3};
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].position[1]: expected a number"));
  j["keys"][1]["position"] = {1, 2, 1e9};
  EXPECT_THAT(errorOf(j), HasSubstr("keys[1].position[2]"));
}

}  // namespace
}  // namespace handshape
