// pose-format `.pose` files: the shared MediaPipe Holistic recordings read
// with their header and body; small files written here in each header
// version read back; cut and corrupted files give an error with the offset.
#include "handshape/formats/pose_format.h"

#include "handshape/core/file_io.h"

#include <gtest/gtest.h>

#include "support/external_data.h"
#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace handshape {
namespace {

std::string sharedPose(const std::string& name) {
  return testing::externalFile(HANDSHAPE_EXTERNAL_DIR, "pose-format/" + name);
}

// Writes the little-endian fields of a `.pose` file (the layout of
// docs/file_formats.md, "pose-format files").
struct Writer {
  std::string bytes;
  template <class T>
  Writer& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes.append(b, sizeof(T));
    return *this;
  }
  Writer& str(const std::string& s) {
    put(static_cast<std::uint16_t>(s.size()));
    bytes += s;
    return *this;
  }
};

// A header with one hand component of 21 points ("XYZC") named `name`, and a
// 2-point "BODY" component before it so that offsets matter.
void header(Writer& w, float version, const std::string& name, const std::string& body = "BODY",
            const std::array<std::string, 2>& body_points = {"A", "B"}) {
  w.put(version).put<std::uint16_t>(1000).put<std::uint16_t>(800).put<std::uint16_t>(0);
  w.put<std::uint16_t>(2);
  w.str(body).str("XYZC").put<std::uint16_t>(2).put<std::uint16_t>(1).put<std::uint16_t>(0);
  w.str(body_points[0]).str(body_points[1]).put<std::uint16_t>(0).put<std::uint16_t>(1);
  w.str(name).str("XYZC").put<std::uint16_t>(21).put<std::uint16_t>(0).put<std::uint16_t>(1);
  for (int i = 0; i < 21; ++i) w.str("P" + std::to_string(i));
  w.put<std::uint16_t>(255).put<std::uint16_t>(0).put<std::uint16_t>(0);
}

constexpr std::size_t kPoints = 23;  // 2 body + 21 hand
// The value stored for frame f, point p, dim d; the hand's point 3 has
// confidence 0 in frame 1.
float value(std::size_t f, std::size_t p, std::size_t d) {
  return static_cast<float>(100 * f + 3 * p + d) + 0.5f;
}
float conf(std::size_t f, std::size_t p) { return (f == 1 && p == 2 + 3) ? 0.0f : 0.75f; }

// Versions 0.1 and 0.2: coordinates of all frames, then confidences.
std::string poseFile(float version, std::size_t frames,
                     const std::string& hand = "RIGHT_HAND_LANDMARKS",
                     const std::string& body = "BODY",
                     const std::array<std::string, 2>& body_points = {"A", "B"}) {
  Writer w;
  header(w, version, hand, body, body_points);
  if (version < 0.15f) {
    w.put<std::uint16_t>(25).put(static_cast<std::uint16_t>(frames));
  } else {
    w.put(25.0f).put(static_cast<std::uint32_t>(frames));
  }
  w.put<std::uint16_t>(1);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t p = 0; p < kPoints; ++p)
      for (std::size_t d = 0; d < 3; ++d) w.put(value(f, p, d));
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t p = 0; p < kPoints; ++p) w.put(conf(f, p));
  return w.bytes;
}

// Version 0.0: per frame people, per person an id and its points with the
// confidence interleaved. Frame 2 has no person; frame 0 has two.
std::string poseFileV00() {
  Writer w;
  header(w, 0.0f, "LEFT_HAND_LANDMARKS");
  w.put<std::uint16_t>(30).put<std::uint16_t>(3);
  for (std::size_t f = 0; f < 3; ++f) {
    const std::uint16_t people = f == 0 ? 2 : f == 1 ? 1 : 0;
    w.put(people);
    for (std::uint16_t person = 0; person < people; ++person) {
      w.put<std::int16_t>(static_cast<std::int16_t>(person));
      for (std::size_t p = 0; p < kPoints; ++p) {
        for (std::size_t d = 0; d < 3; ++d) w.put(person == 0 ? value(f, p, d) : -1.0f);
        w.put(conf(f, p));
      }
    }
  }
  return w.bytes;
}

void expectSynthetic(const PoseFile& f, std::size_t frames) {
  ASSERT_EQ(f.header.components.size(), 2u);
  EXPECT_EQ(f.header.width, 1000);
  EXPECT_EQ(f.header.height, 800);
  EXPECT_EQ(f.header.dims, 3u);
  EXPECT_EQ(f.header.totalPoints(), kPoints);
  EXPECT_EQ(f.header.components[0].limbs.size(), 1u);
  EXPECT_EQ(f.header.components[1].colors.size(), 1u);
  EXPECT_EQ(f.header.components[1].points[20], "P20");
  ASSERT_EQ(f.frames, frames);
  ASSERT_EQ(f.people, 1u);
  for (std::size_t fr = 0; fr < std::min<std::size_t>(frames, 2); ++fr)
    for (std::size_t p = 0; p < kPoints; ++p) {
      for (std::size_t d = 0; d < 3; ++d) EXPECT_EQ(f.coordinate(fr, 0, p, d), value(fr, p, d));
      EXPECT_EQ(f.pointConfidence(fr, 0, p), conf(fr, p));
    }
}

TEST(PoseFormat, ReadsEachHeaderVersion) {
  Result<PoseFile> v01 = parsePoseFile(poseFile(0.1f, 3));
  ASSERT_TRUE(v01.ok()) << v01.error();
  EXPECT_EQ(v01.value().fps, 25.0);
  expectSynthetic(v01.value(), 3);
  Result<PoseFile> v02 = parsePoseFile(poseFile(0.2f, 4));
  ASSERT_TRUE(v02.ok()) << v02.error();
  EXPECT_EQ(v02.value().fps, 25.0);
  expectSynthetic(v02.value(), 4);
  Result<PoseFile> v00 = parsePoseFile(poseFileV00());
  ASSERT_TRUE(v00.ok()) << v00.error();
  EXPECT_EQ(v00.value().fps, 30.0);
  expectSynthetic(v00.value(), 3);           // the second person of frame 0 is dropped
  for (std::size_t p = 0; p < kPoints; ++p)  // no person: zeros
    EXPECT_EQ(v00.value().pointConfidence(2, 0, p), 0.0f);
  Result<PoseFile> v03 = parsePoseFile(poseFile(0.3f, 1));
  ASSERT_FALSE(v03.ok());
  EXPECT_NE(v03.error().find("offset 0: unsupported pose-format version"), std::string::npos)
      << v03.error();
}

TEST(PoseFormat, HandLandmarksTakeConfidenceAsWeightAndScaleZByTheWidth) {
  Result<PoseFile> f = parsePoseFile(poseFile(0.2f, 2));
  ASSERT_TRUE(f.ok()) << f.error();
  Result<LandmarkSequence> right = poseHandLandmarks(f.value(), Side::Right);
  ASSERT_TRUE(right.ok()) << right.error();
  EXPECT_EQ(right.value().units, LandmarkUnits::ImagePixels);
  EXPECT_EQ(right.value().handedness, Side::Right);
  ASSERT_EQ(right.value().frames.size(), 2u);
  const LandmarkFrame& f0 = right.value().frames[0];
  double z_mean = 0;  // z is taken from the frame's mean
  for (std::size_t i = 0; i < kLandmarkCount; ++i)
    z_mean += static_cast<double>(value(0, 2 + i, 2)) / kLandmarkCount;
  for (std::size_t i = 0; i < kLandmarkCount; ++i) {
    EXPECT_TRUE(f0.present[i]);
    EXPECT_DOUBLE_EQ(f0.confidence[i], 0.75);
    EXPECT_DOUBLE_EQ(f0.points[i].x(), value(0, 2 + i, 0));
    EXPECT_DOUBLE_EQ(f0.points[i].y(), value(0, 2 + i, 1));
    EXPECT_NEAR(f0.points[i].z(), 1000.0 * (static_cast<double>(value(0, 2 + i, 2)) - z_mean),
                1e-6);  // × width
  }
  const LandmarkFrame& f1 = right.value().frames[1];
  EXPECT_FALSE(f1.present[3]);  // confidence 0: missing
  EXPECT_EQ(f1.confidence[3], 0.0);
  EXPECT_TRUE(f1.points[3].isZero());
  EXPECT_EQ(f1.presentCount(), 20);
  Result<LandmarkSequence> left = poseHandLandmarks(f.value(), Side::Left);
  ASSERT_FALSE(left.ok());
  EXPECT_NE(left.error().find("no left hand component"), std::string::npos) << left.error();
}

TEST(PoseFormat, ArmPointsAreFoundByNameAndPlacedAtTheHandsWrist) {
  // The body component names its points in another order than MediaPipe's
  // 33: the reader looks them up by name.
  const std::string bytes =
      poseFile(0.2f, 2, "RIGHT_HAND_LANDMARKS", "POSE_LANDMARKS", {"RIGHT_ELBOW", "RIGHT_WRIST"});
  Result<PoseFile> f = parsePoseFile(bytes);
  ASSERT_TRUE(f.ok()) << f.error();
  PoseHandOptions stored;
  stored.arm_depth = PoseHandOptions::ArmDepth::Stored;
  Result<LandmarkSequence> hand = poseHandLandmarks(f.value(), Side::Right, stored);
  ASSERT_TRUE(hand.ok()) << hand.error();
  for (std::size_t fr = 0; fr < 2; ++fr) {
    const LandmarkFrame& lf = hand.value().frames[fr];
    ASSERT_TRUE(lf.arm.has_value());
    EXPECT_FALSE(lf.arm->shoulder.present());  // not in the component
    EXPECT_FALSE(lf.arm->other_shoulder.present());
    ASSERT_TRUE(lf.arm->elbow.present());
    EXPECT_DOUBLE_EQ(lf.arm->elbow.confidence, 0.75);
    // The elbow's offset from the body's wrist (point 1), at the hand's
    // wrist landmark; z times the width.
    auto v = [&](std::size_t point, std::size_t dim) {
      return static_cast<double>(value(fr, point, dim));
    };
    const Vec3 offset(v(0, 0) - v(1, 0), v(0, 1) - v(1, 1), 1000.0 * (v(0, 2) - v(1, 2)));
    EXPECT_LT((lf.arm->elbow.position - lf.points[0] - offset).norm(), 1e-6);
  }
  // The default depth: the elbow a forearm's length behind the wrist.
  Result<LandmarkSequence> lengths = poseHandLandmarks(f.value(), Side::Right);
  ASSERT_TRUE(lengths.ok());
  const LandmarkFrame& l0 = lengths.value().frames[0];
  const double palm = (l0.points[9] - l0.points[0]).norm();  // both frames alike
  const Vec3 forearm = l0.arm->elbow.position - l0.points[0];
  EXPECT_NEAR(forearm.norm(), PoseHandOptions{}.forearm_per_palm * palm, 1e-6);
  EXPECT_GT(forearm.z(), 0);  // farther from the camera than the wrist
  // Without the option, or without a body component, no arm.
  PoseHandOptions none;
  none.arm = false;
  EXPECT_FALSE(poseHandLandmarks(f.value(), Side::Right, none).value().frames[0].arm);
  Result<PoseFile> plain = parsePoseFile(poseFile(0.2f, 2));
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(poseHandLandmarks(plain.value(), Side::Right).value().frames[0].arm);
  // A millimetre scale scales the arm with the hand.
  const LandmarkSequence mm = scaledToWorldMetres(lengths.value(), 2.0);
  EXPECT_NEAR((mm.frames[0].arm->elbow.position - mm.frames[0].points[0]).norm(),
              0.002 * forearm.norm(), 1e-9);
}

TEST(PoseFormat, ImageScaleSetsTheMedianPalmLength) {
  LandmarkSequence s;
  s.units = LandmarkUnits::ImagePixels;
  for (double palm : {40.0, 50.0, 90.0}) {
    LandmarkFrame f;
    f.points[0] = Vec3(10, 10, 0);
    f.points[9] = Vec3(10, 10 + palm, 0);
    f.present[0] = f.present[9] = true;
    f.confidence[0] = f.confidence[9] = 1;
    s.frames.push_back(f);
  }
  s.frames.push_back(LandmarkFrame{});  // no hand: not counted
  Result<ImageHandScale> scale = imageHandScale(s, 100.0);
  ASSERT_TRUE(scale.ok()) << scale.error();
  EXPECT_DOUBLE_EQ(scale.value().median_palm_units, 50.0);
  EXPECT_DOUBLE_EQ(scale.value().mm_per_unit, 2.0);
  EXPECT_EQ(scale.value().frames_used, 3u);
  const LandmarkSequence m = scaledToWorldMetres(s, scale.value().mm_per_unit);
  EXPECT_EQ(m.units, LandmarkUnits::WorldMetres);
  EXPECT_DOUBLE_EQ((m.frames[1].points[9] - m.frames[1].points[0]).norm(), 0.1);  // 100 mm
  EXPECT_FALSE(imageHandScale(LandmarkSequence{}, 100.0).ok());
}

// Every cut of a file is an error naming an offset, never a crash or a read
// past the end (version 0.1 included, whose frame count comes from the length).
TEST(PoseFormat, TruncatedFilesAreErrorsWithTheOffset) {
  for (float version : {0.0f, 0.1f, 0.2f}) {
    const std::string whole = version == 0.0f ? poseFileV00() : poseFile(version, 3);
    std::size_t errors = 0;
    for (std::size_t cut = 0; cut < whole.size(); cut += 7) {
      Result<PoseFile> r = parsePoseFile(std::string_view(whole).substr(0, cut));
      // Version 0.1 counts whole frames in what is left: a cut at a frame's
      // end reads the frames before it.
      if (version == 0.1f && r.ok()) {
        EXPECT_LT(r.value().frames, 3u) << "cut at " << cut;
        continue;
      }
      ASSERT_FALSE(r.ok()) << "version " << version << " cut at " << cut;
      EXPECT_EQ(r.error().rfind("offset ", 0), 0u) << r.error();
      ++errors;
    }
    EXPECT_GT(errors, 0u);
  }
  // Named offsets: in the version, and inside the second component's name.
  Result<PoseFile> r = parsePoseFile(std::string_view("\0\0", 2));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "offset 0: file ends inside the version (needs 4 bytes, 2 left)");
  const std::string whole = poseFile(0.2f, 1);
  const std::size_t second = whole.find("RIGHT_HAND") - 2;
  Result<PoseFile> in_name = parsePoseFile(std::string_view(whole).substr(0, second + 5));
  ASSERT_FALSE(in_name.ok());
  EXPECT_NE(in_name.error().find("offset " + std::to_string(second) +
                                 ": file ends inside the component 1's name"),
            std::string::npos)
      << in_name.error();
}

// Counts are checked against the bytes left before anything is allocated.
TEST(PoseFormat, CorruptedCountsAreRefusedWithoutAllocating) {
  std::string many_components = poseFile(0.2f, 1);
  many_components[10] = '\xff';  // number of components: 0xffff
  many_components[11] = '\xff';
  Result<PoseFile> a = parsePoseFile(many_components);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().find("offset 12"), std::string::npos) << a.error();

  std::string many_frames = poseFile(0.2f, 1);
  const std::size_t body = many_frames.size() - kPoints * 4 * 4 - 10;
  for (std::size_t i = 4; i < 8; ++i) many_frames[body + i] = '\xff';  // frames: 2^32 - 1
  Result<PoseFile> b = parsePoseFile(many_frames);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().find("4294967295 frames"), std::string::npos) << b.error();

  std::string many_points = poseFile(0.2f, 1);
  const std::size_t points = many_points.find("XYZC", many_points.find("RIGHT_HAND")) + 4;
  many_points[points] = '\xff';  // the hand's number of points: 0xffff
  many_points[points + 1] = '\xff';
  Result<PoseFile> c = parsePoseFile(many_points);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().rfind("offset ", 0), 0u) << c.error();

  // Version 0.0: 65535 frames without people would decode to zeros from 2
  // bytes each; the decoded size is bounded.
  Writer w;
  header(w, 0.0f, "LEFT_HAND_LANDMARKS");
  w.put<std::uint16_t>(30).put<std::uint16_t>(65535);
  for (int i = 0; i < 65535; ++i) w.put<std::uint16_t>(0);
  Result<PoseFile> d = parsePoseFile(w.bytes);
  ASSERT_TRUE(d.ok()) << d.error();  // 65535 × 23 × 4 floats is within the limit
  EXPECT_EQ(d.value().frames, 65535u);
}

TEST(PoseFormat, SharedMediaPipeHolisticFilesReadAsVersion01) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(sharedPose("mediapipe.pose"));
  for (const char* name : {"mediapipe.pose", "mediapipe_long.pose"}) {
    Result<PoseFile> f = readPoseFile(sharedPose(name));
    ASSERT_TRUE(f.ok()) << f.error();
    const PoseHeader& h = f.value().header;
    EXPECT_NEAR(h.version, 0.1, 1e-6) << name;
    EXPECT_EQ(h.width, 1250);
    EXPECT_EQ(h.height, 1250);
    ASSERT_EQ(h.components.size(), 4u);
    EXPECT_EQ(h.components[0].name, "POSE_LANDMARKS");
    EXPECT_EQ(h.components[1].name, "FACE_LANDMARKS");
    EXPECT_EQ(h.dims, 3u);
    EXPECT_EQ(f.value().fps, 24.0);
    EXPECT_EQ(f.value().people, 1u);
    // The body is whole frames: header + frames × points × 4 floats.
    const auto size = std::filesystem::file_size(sharedPose(name));
    EXPECT_EQ(f.value().data.size() + f.value().confidence.size(),
              f.value().frames * h.totalPoints() * 4);
    EXPECT_LT(f.value().frames * h.totalPoints() * 16, size);
    for (Side side : {Side::Left, Side::Right}) {
      const PoseComponent* c = h.component(*poseHandComponent(h, side));
      ASSERT_NE(c, nullptr);
      ASSERT_EQ(c->points.size(), kLandmarkCount);
      EXPECT_EQ(c->format, "XYZC");
      for (std::size_t i = 0; i < kLandmarkCount; ++i) {  // MediaPipe Hands' order
        std::string lower = c->points[i];
        for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        // MediaPipe's INDEX_FINGER_MCP is this project's index_mcp.
        if (const auto at = lower.find("_finger"); at != std::string::npos) lower.erase(at, 7);
        EXPECT_EQ(lower, kLandmarkNames[i]) << name << " point " << i;
      }
    }
    // Only the right hand is detected in these recordings; its points lie
    // in the image (pixels).
    Result<LandmarkSequence> left = poseHandLandmarks(f.value(), Side::Left);
    Result<LandmarkSequence> right = poseHandLandmarks(f.value(), Side::Right);
    ASSERT_TRUE(left.ok() && right.ok());
    std::size_t left_frames = 0, right_frames = 0;
    for (const LandmarkFrame& lf : left.value().frames) left_frames += lf.handPresent();
    for (const LandmarkFrame& lf : right.value().frames) {
      right_frames += lf.handPresent();
      for (std::size_t i = 0; i < kLandmarkCount; ++i)
        if (lf.present[i]) {
          EXPECT_GE(lf.points[i].x(), 0);
          EXPECT_LE(lf.points[i].x(), 1250);
        }
    }
    EXPECT_EQ(left_frames, 0u) << name;
    EXPECT_GT(right_frames, f.value().frames / 2) << name;
    // POSE_LANDMARKS holds both shoulders, elbows and wrists (8 points, by
    // name): every frame with the hand has its arm.
    std::size_t arms = 0;
    for (const LandmarkFrame& lf : right.value().frames)
      if (lf.handPresent() && lf.arm && lf.arm->elbow.present() && lf.arm->shoulder.present() &&
          lf.arm->other_shoulder.present())
        ++arms;
    EXPECT_EQ(arms, right_frames) << name;
  }
}

TEST(PoseFormat, SharedFileCutAnywhereIsAnErrorWithTheOffset) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(sharedPose("mediapipe.pose"));
  Result<std::string> bytes = readTextFile(sharedPose("mediapipe.pose"), kMaxPoseFileBytes);
  ASSERT_TRUE(bytes.ok()) << bytes.error();
  const std::string& whole = bytes.value();
  for (std::size_t cut : {std::size_t{1}, std::size_t{9}, std::size_t{100}, std::size_t{2712},
                          std::size_t{2721}, whole.size() / 2, whole.size() - 1}) {
    Result<PoseFile> r = parsePoseFile(std::string_view(whole).substr(0, cut));
    ASSERT_FALSE(r.ok()) << "cut at " << cut;
    EXPECT_EQ(r.error().rfind("offset ", 0), 0u) << r.error();
  }
}

// Found by fuzz_pose_format: a frame block of zero floats copied nothing
// from a null pointer (undefined behaviour, caught by UBSan in the asan
// preset). Whatever the file means, reading it must be defined.
TEST(PoseFormat, AnEmptyFloatBlockIsReadWithoutUndefinedBehaviour) {
  Result<std::string> bytes = readTextFile(
      std::string(HANDSHAPE_FUZZ_CORPUS_DIR) + "/pose_format/regression_empty_float_block.pose",
      1 << 20, "the regression input");
  ASSERT_TRUE(bytes.ok()) << bytes.error();
  const Result<PoseFile> file = parsePoseFile(bytes.value());
  if (!file.ok()) {
    EXPECT_FALSE(file.error().empty());
  }
}

}  // namespace
}  // namespace handshape
