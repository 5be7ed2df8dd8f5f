#include "handshape/formats/bvh.h"

#include "handshape/model/hand_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace handshape {
namespace {

using ::testing::HasSubstr;

// The writer prints 6 decimals: angles to 5e-7° (8.7e-9 rad) and offsets to
// 5e-7 units. Over a 4-joint chain of at most 20 cm that moves a tip by
// < 1e-6 cm; 1e-5 cm (0.1 µm) leaves room for the sum and nothing more.
constexpr double kBvhRoundTripCm = 1e-5;

HandshapeSequence testSequence(Side side) {
  HandshapeSequence seq;
  seq.side = side;
  seq.interpolation = Interpolation::Smooth;
  const auto key = [&](double t, auto&& edit) {
    SequenceKey k;
    k.time = t;
    edit(k.handshape.controls);
    seq.keys.push_back(k);
  };
  key(0.0, [](HandshapeControls&) {});
  key(0.3, [](HandshapeControls& c) {  // fist, thumb across
    for (Finger f : kFingers) c.finger(f).bend = 200;
    c.thumb = {.spread = 60, .bend = 110, .mcp = 40, .ip = 60};
  });
  key(0.65, [](HandshapeControls& c) {  // spread 5, thumb fully opposed
    c.finger(Finger::Index).spread = -25;
    c.finger(Finger::Ring).spread = 20;
    c.finger(Finger::Pinky).spread = 30;
    c.finger(Finger::Middle).hook = 120;
    c.thumb = {.spread = 90, .bend = 90, .mcp = -10, .ip = -15};
  });
  key(1.0, [](HandshapeControls& c) {  // hyperextended, thumb behind the palm plane
    for (Finger f : kFingers) c.finger(f).bend = -15;
    c.thumb = {.spread = 10, .bend = -25, .mcp = 55, .ip = 80};
  });
  return seq;
}

void expectRoundTrip(Side side) {
  const HandModel& model = HandModel::standard();
  const HandshapeSequence seq = testSequence(side);
  const std::string text = bvhFromSequence(model, seq, 30);
  Result<BvhClip> clip = parseBvh(text);
  ASSERT_TRUE(clip.ok()) << clip.error();
  ASSERT_EQ(clip.value().joints.size(), 17u);  // the forearm and the 16 bodies
  ASSERT_EQ(clip.value().frames.size(), 31u);
  EXPECT_NEAR(clip.value().frame_time, 1.0 / 30, 1e-6);
  const Mat3 a = palmToYUp();
  double worst = 0;
  for (std::size_t f = 0; f < clip.value().frames.size(); ++f) {
    HandPose pose;
    poseFromControls(model, sampleControls(model, seq, static_cast<double>(f) / 30), pose, nullptr,
                     {.side = side});
    const BvhPositions p = bvhPositions(clip.value(), f);
    for (std::size_t b = 0; b < 16; ++b) {
      const Vec3 expected = a * pose.bodies[b].translation * 0.1;
      worst = std::max(worst, (p.joints[1 + b] - expected).norm());
    }
    // The forearm's origin is the wrist's centre, the palm's.
    worst = std::max(worst, p.joints[0].norm());
    ASSERT_EQ(p.end_sites.size(), 5u);
    const std::array<Landmark, 5> tips = {Landmark::ThumbTip, Landmark::IndexTip,
                                          Landmark::MiddleTip, Landmark::RingTip,
                                          Landmark::PinkyTip};
    for (std::size_t t = 0; t < tips.size(); ++t) {
      const Vec3 expected = a * pose.landmarks[index(tips[t])] * 0.1;
      worst = std::max(worst, (p.end_sites[t] - expected).norm());
    }
  }
  EXPECT_LT(worst, kBvhRoundTripCm);
}

TEST(Bvh, RightHandSequenceRoundTripsToTheModelsFk) { expectRoundTrip(Side::Right); }
TEST(Bvh, LeftHandSequenceRoundTripsToTheModelsFk) { expectRoundTrip(Side::Left); }

// The root joint's rotation holds a handshape's orientation: H's middle
// fingertip lies along +X (the signer's left) from the wrist, U's along +Y.
TEST(Bvh, AnOrientedHandshapeIsHeldByTheRootRotation) {
  const HandModel& model = HandModel::standard();
  Handshape u;
  Handshape h;
  h.orientation = makeOrientation(Vec3::UnitX(), -Vec3::UnitZ()).value();
  for (const auto& [shape, along] : {std::pair{u, Vec3::UnitY()}, {h, Vec3::UnitX()}}) {
    Result<BvhClip> clip = parseBvh(bvhFromHandshape(model, shape));
    ASSERT_TRUE(clip.ok()) << clip.error();
    const BvhPositions p = bvhPositions(clip.value(), 0);
    // The middle finger's distal joint's end site is its tip.
    const Vec3 d = (p.end_sites[2] - p.joints[0]).normalized();
    EXPECT_GT(d.dot(along), 0.99) << d.transpose();
  }
}

// The forearm is the root; the palm's three channels (Y X Z) are the wrist's
// angles (docs/file_formats.md, "BVH"): -pronation, flexion, -deviation for
// a right hand, the signs of the first and last flipped for a left one. The
// hand keeps its orientation: the palm's world frame is the same with any
// wrist, the forearm turns behind it.
TEST(Bvh, ThePalmsChannelsAreTheWristAngles) {
  const HandModel& model = HandModel::standard();
  const WristAngles wrist{.flexion = 35, .deviation = -12, .forearm_rotation = 50};
  for (Side side : {Side::Right, Side::Left}) {
    Handshape h;
    h.side = side;
    h.orientation = makeOrientation(Vec3::UnitX(), -Vec3::UnitZ(), wrist).value();
    Handshape straight = h;
    straight.orientation->wrist = {};
    Result<BvhClip> clip = parseBvh(bvhFromHandshape(model, h));
    Result<BvhClip> plain = parseBvh(bvhFromHandshape(model, straight));
    ASSERT_TRUE(clip.ok() && plain.ok());
    const std::vector<double>& v = clip.value().frames[0];
    const double sign = side == Side::Right ? 1.0 : -1.0;
    constexpr double kPrintedDeg = 1e-5;
    EXPECT_NEAR(v[6], -sign * wrist.forearm_rotation, kPrintedDeg);
    EXPECT_NEAR(v[7], wrist.flexion, kPrintedDeg);
    EXPECT_NEAR(v[8], -sign * wrist.deviation, kPrintedDeg);
    const BvhPositions p = bvhPositions(clip.value(), 0), q = bvhPositions(plain.value(), 0);
    for (std::size_t t = 0; t < p.end_sites.size(); ++t)
      EXPECT_LT((p.end_sites[t] - q.end_sites[t]).norm(), kBvhRoundTripCm) << t;
    // The forearm's channels differ: it is what the wrist turns.
    EXPECT_GT(std::abs(v[3] - plain.value().frames[0][3]) +
                  std::abs(v[4] - plain.value().frames[0][4]) +
                  std::abs(v[5] - plain.value().frames[0][5]),
              10.0);
  }
}

// The root trajectory is the forearm's position channels (the signer's space
// is the file's, centimetres); the hand moves with it, its shape unchanged.
TEST(Bvh, ARootTrajectoryMovesTheForearm) {
  const HandModel& model = HandModel::standard();
  HandshapeSequence seq = testSequence(Side::Right);
  seq.keys[2].position = Vec3(120, -60, 30);
  Result<BvhClip> clip = parseBvh(bvhFromSequence(model, seq, 30));
  Result<BvhClip> still = parseBvh(bvhFromSequence(model, testSequence(Side::Right), 30));
  ASSERT_TRUE(clip.ok() && still.ok());
  for (std::size_t f = 0; f < clip.value().frames.size(); ++f) {
    const Vec3 at = samplePosition(seq, static_cast<double>(f) / 30) * 0.1;
    const std::vector<double>& v = clip.value().frames[f];
    EXPECT_LT((Vec3(v[0], v[1], v[2]) - at).norm(), kBvhRoundTripCm) << f;
    const BvhPositions p = bvhPositions(clip.value(), f), q = bvhPositions(still.value(), f);
    EXPECT_LT((p.end_sites[1] - at - q.end_sites[1]).norm(), kBvhRoundTripCm) << f;
  }
}

TEST(Bvh, RestPoseIsFlatWithOffsetsAlongTheBones) {
  const HandModel& model = HandModel::standard();
  Result<BvhClip> clip = parseBvh(bvhFromHandshape(model, Handshape{}));
  ASSERT_TRUE(clip.ok()) << clip.error();
  const std::vector<BvhJoint>& j = clip.value().joints;
  // With every channel zero each bone points up the file's +Y, so a child's
  // offset is (0, segment length, 0): the rest rotations are in the channels.
  const FingerGeometry& index_finger = model.finger(Finger::Index);
  // Joint 0 is the forearm, 1 + b body b.
  EXPECT_EQ(j[6].name, "index_middle");
  EXPECT_NEAR((j[6].offset - Vec3(0, index_finger.proximal_length * 0.1, 0)).norm(), 0, 1e-6);
  EXPECT_NEAR((j[7].offset - Vec3(0, index_finger.middle_length * 0.1, 0)).norm(), 0, 1e-6);
  ASSERT_TRUE(j[7].end_site.has_value());
  EXPECT_NEAR((*j[7].end_site - Vec3(0, index_finger.distal_length * 0.1, 0)).norm(), 0, 1e-6);
  EXPECT_NEAR((j[3].offset - Vec3(0, model.thumb().metacarpal_length * 0.1, 0)).norm(), 0, 1e-6);
  // The palm sits at the forearm's origin (the wrist's centre); its children
  // at their joint centres (file axes: x = palm y).
  EXPECT_EQ(j[1].offset, Vec3::Zero());
  EXPECT_NEAR(j[5].offset.x(), index_finger.mcp_position.y() * 0.1, 1e-6);
  EXPECT_NEAR(j[5].offset.y(), index_finger.mcp_position.z() * 0.1, 1e-6);
  EXPECT_NEAR(j[5].offset.z(), index_finger.mcp_position.x() * 0.1, 1e-6);
  // The neutral thumb needs its rest twist in the channels (BVH has no rest
  // rotations): the metacarpal's channels (after the forearm's 6 and the
  // palm's 3) are not all zero.
  const std::vector<double>& v = clip.value().frames[0];
  const double thumb_channels = std::abs(v[9]) + std::abs(v[10]) + std::abs(v[11]);
  EXPECT_GT(thumb_channels, 45.0);
}

TEST(Bvh, ChannelOrdersAndEndSites) {
  Result<BvhClip> clip = parseBvh(bvhFromHandshape(HandModel::standard(), Handshape{}));
  ASSERT_TRUE(clip.ok()) << clip.error();
  const std::vector<BvhJoint>& j = clip.value().joints;
  using C = BvhChannel;
  ASSERT_EQ(j.size(), 17u);
  EXPECT_EQ(j[0].name, "forearm");
  EXPECT_EQ(j[0].parent, -1);
  EXPECT_EQ(j[0].channels, (std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation,
                                           C::Yrotation, C::Xrotation}));
  // The palm (the wrist) and the thumb: Y X Z.
  for (int b : {1, 2, 3, 4})
    EXPECT_EQ(j[static_cast<std::size_t>(b)].channels,
              (std::vector<C>{C::Yrotation, C::Xrotation, C::Zrotation}));
  for (int b = 5; b < 17; ++b)
    EXPECT_EQ(j[static_cast<std::size_t>(b)].channels,
              (std::vector<C>{C::Zrotation, C::Yrotation, C::Xrotation}));
  int end_sites = 0;
  for (const BvhJoint& joint : j) end_sites += joint.end_site ? 1 : 0;
  EXPECT_EQ(end_sites, 5);
  EXPECT_EQ(clip.value().channelCount(), 6u + 16u * 3u);
  EXPECT_EQ(j[1].name, "palm");
  EXPECT_EQ(j[1].parent, 0) << "the palm's parent is the forearm";
  for (std::size_t b = 1; b < 16; ++b) EXPECT_EQ(j[1 + b].parent, 1 + kBodyParents[b]);
}

// The middle Euler angle of every joint stays far from ±90° over the whole
// range of the controls, so no frame is written in gimbal lock.
TEST(Bvh, NoGimbalLockOverTheRangeOfMotion) {
  const HandModel& model = HandModel::standard();
  std::vector<HandPose> poses;
  for (double theta = -25; theta <= 120; theta += 5)
    for (double phi = 10; phi <= 90; phi += 5) {
      HandshapeControls c;
      c.thumb.bend = theta;
      c.thumb.spread = phi;
      c.thumb.mcp = 55;
      for (Finger f : kFingers) {
        c.finger(f).spread = phi < 50 ? -25 : 30;
        c.finger(f).bend = theta + 90;
        c.finger(f).hook = 120;
      }
      poses.emplace_back();
      poseFromControls(model, c, poses.back());
    }
  Result<BvhClip> clip = parseBvh(writeBvh(model, Side::Right, poses, 0.1));
  ASSERT_TRUE(clip.ok()) << clip.error();
  double worst_middle = 0;
  for (const std::vector<double>& frame : clip.value().frames)
    for (std::size_t b = 0; b < 16; ++b)  // body b's channels follow the forearm's 6
      worst_middle = std::max(worst_middle, std::abs(frame[6 + 3 * b + 1]));
  EXPECT_LT(worst_middle, 60.0);
}

TEST(Bvh, ChannelsStayContinuousBetweenFrames) {
  const HandModel& model = HandModel::standard();
  Result<BvhClip> clip = parseBvh(bvhFromSequence(model, testSequence(Side::Right), 60));
  ASSERT_TRUE(clip.ok()) << clip.error();
  const auto& frames = clip.value().frames;
  for (std::size_t f = 1; f < frames.size(); ++f)
    for (std::size_t c = 3; c < frames[f].size(); ++c)
      EXPECT_LT(std::abs(frames[f][c] - frames[f - 1][c]), 90.0)
          << "frame " << f << " channel " << c;
}

TEST(Bvh, FrameCountCoversTheWholeSequence) {
  const HandModel& model = HandModel::standard();
  HandshapeSequence seq = testSequence(Side::Right);
  seq.keys.back().time = 1.01;  // not on the 30 fps grid: one more frame holds the end
  Result<BvhClip> clip = parseBvh(bvhFromSequence(model, seq, 30));
  ASSERT_TRUE(clip.ok()) << clip.error();
  EXPECT_EQ(clip.value().frames.size(), 32u);
  HandPose last;
  poseFromControls(model, seq.keys.back().handshape.controls, last);
  const BvhPositions p = bvhPositions(clip.value(), 31);
  EXPECT_NEAR(
      (p.end_sites[1] - palmToYUp() * last.landmarks[index(Landmark::IndexTip)] * 0.1).norm(), 0,
      kBvhRoundTripCm);
}

TEST(Bvh, UnitsAndMixamoNames) {
  const HandModel& model = HandModel::standard();
  Handshape left;
  left.side = Side::Left;
  Result<BvhClip> clip =
      parseBvh(bvhFromHandshape(model, left, {.units_per_mm = 1.0, .naming = BvhNaming::Mixamo}));
  ASSERT_TRUE(clip.ok()) << clip.error();
  const std::vector<BvhJoint>& j = clip.value().joints;
  EXPECT_EQ(j[0].name, "LeftForeArm");
  EXPECT_EQ(j[1].name, "LeftHand");
  EXPECT_EQ(j[2].name, "LeftHandThumb1");
  EXPECT_EQ(j[7].name, "LeftHandIndex3");
  EXPECT_EQ(j[16].name, "LeftHandPinky3");
  EXPECT_NEAR(j[6].offset.y(), model.finger(Finger::Index).proximal_length, 1e-6);  // millimetres
  EXPECT_EQ(bvhForearmName(BvhNaming::Mixamo, Side::Right), "RightForeArm");
  EXPECT_EQ(bvhJointNames(BvhNaming::Mixamo, Side::Right)[7], "RightHandMiddle1");
}

// --- Malformed input -----------------------------------------------------------

std::string validText() {
  return bvhFromSequence(HandModel::standard(), testSequence(Side::Right), 10);
}

std::string errorOf(const std::string& text) {
  Result<BvhClip> r = parseBvh(text);
  EXPECT_FALSE(r.ok()) << "expected an error";
  return r.ok() ? std::string() : r.error();
}

std::string replaceFirst(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(BvhMalformed, Truncated) {
  const std::string text = validText();
  // Cut at a line's end halfway through the hierarchy (a cut inside a word
  // would read as a misspelt keyword instead).
  EXPECT_THAT(errorOf(text.substr(0, text.rfind('\n', text.find("MOTION") / 2) + 1)),
              HasSubstr("end of file"));
  EXPECT_THAT(errorOf(text.substr(0, text.find("  JOINT index_proximal"))),
              HasSubstr("end of file inside joint \"palm\" (missing \"}\")"));
  // Cut in the motion: the last frame line is short or missing.
  const std::string cut = text.substr(0, text.size() - 40);
  EXPECT_THAT(errorOf(cut), HasSubstr("frame 10"));
  EXPECT_THAT(errorOf(""), HasSubstr("expected \"HIERARCHY\", got end of file"));
}

TEST(BvhMalformed, MissingFramesAndWrongCounts) {
  const std::string text = validText();
  EXPECT_THAT(errorOf(replaceFirst(text, "Frames: 11", "Frames: 12")),
              HasSubstr("Frames: 12 but only 11 frame lines"));
  EXPECT_THAT(errorOf(replaceFirst(text, "Frames: 11", "Frames: 10")),
              HasSubstr("more frame lines than Frames: 10"));
  EXPECT_THAT(errorOf(replaceFirst(text, "Frames: 11", "Frames: -1")),
              HasSubstr("Frames: expected a whole number"));
  EXPECT_THAT(errorOf(replaceFirst(text, "Frame Time: 0.100000", "Frame Time: 0")),
              HasSubstr("Frame Time must be positive"));
  EXPECT_THAT(errorOf(text.substr(0, text.find("MOTION"))), HasSubstr("missing MOTION"));
  // One value too few in the first frame line.
  const auto first_frame = text.find('\n', text.find("Frame Time")) + 1;
  std::string short_line = text;
  short_line.erase(first_frame, short_line.find(' ', first_frame) - first_frame + 1);
  EXPECT_THAT(errorOf(short_line), HasSubstr("frame 0 (line"));
  EXPECT_THAT(errorOf(short_line), HasSubstr("expected 54 values, got 53"));
}

TEST(BvhMalformed, WrongTypesAndNonFiniteValues) {
  const std::string text = validText();
  const auto first_frame = text.find('\n', text.find("Frame Time")) + 1;
  std::string nan = text;
  nan.replace(first_frame, 1, "nan ");
  EXPECT_THAT(errorOf(nan), HasSubstr("frame 0 (line"));
  EXPECT_THAT(errorOf(nan), HasSubstr("not a finite number (nan)"));
  std::string inf = text;
  inf.insert(first_frame, "inf ");
  EXPECT_THAT(errorOf(inf), HasSubstr("not a finite number (inf)"));
  EXPECT_THAT(errorOf(replaceFirst(text, "OFFSET 0.000000", "OFFSET zero")),
              HasSubstr(": OFFSET: expected a number, got \"zero\""));
  EXPECT_THAT(errorOf(replaceFirst(text, "CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation")),
              HasSubstr("unknown channel \"Wrotation\""));
  EXPECT_THAT(errorOf(replaceFirst(text, "CHANNELS 3 Zrotation Yrotation",
                                   "CHANNELS 3 Zrotation Zrotation")),
              HasSubstr("channel Zrotation listed twice"));
  EXPECT_THAT(errorOf(replaceFirst(text, "CHANNELS 6", "CHANNELS 7")),
              HasSubstr("CHANNELS: expected a count from 0 to 6"));
  EXPECT_THAT(errorOf(replaceFirst(text, "JOINT", "BONE")),
              HasSubstr("expected JOINT, End Site or \"}\", got \"BONE\""));
  EXPECT_THAT(errorOf(replaceFirst(text, "End Site", "End Point")),
              HasSubstr("expected \"Site\", got \"Point\""));
  EXPECT_THAT(errorOf(replaceFirst(text, "HIERARCHY", "HIERARCHIE")), HasSubstr("line 1"));
}

TEST(BvhMalformed, ErrorsNameTheLine) {
  const std::string text =
      replaceFirst(validText(), "OFFSET 0.000000 0.000000 0.000000", "OFFSET 0.000000 0.000000");
  // The third coordinate is now the CHANNELS keyword on line 5.
  EXPECT_THAT(errorOf(text), HasSubstr("line 5: OFFSET: expected a number, got \"CHANNELS\""));
}

}  // namespace
}  // namespace handshape
