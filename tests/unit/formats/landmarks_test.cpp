#include "handshape/formats/landmarks.h"

#include "handshape/core/file_io.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/external_data.h"
#include <string>

namespace handshape {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::string externalFile(const std::string& name) {
  return testing::externalFile(HANDSHAPE_EXTERNAL_DIR, "tfjs-asl-hand/" + name);
}

// 21 distinct points in metres; point i = (i, 2i, 3i) mm.
json pointArrays(std::size_t count = 21) {
  json points = json::array();
  for (std::size_t i = 0; i < count; ++i) {
    const double v = static_cast<double>(i) * 1e-3;
    points.push_back({v, 2 * v, 3 * v});
  }
  return points;
}

json pointObjects(double offset = 0) {
  json points = json::array();
  for (int i = 0; i < kLandmarkCount; ++i) {
    const double v = i * 1e-3 + offset;
    points.push_back({{"x", v}, {"y", 2 * v}, {"z", 3 * v}, {"visibility", 0.0}});
  }
  return points;
}

std::string errorOf(std::string_view text, const LandmarkReadOptions& options = {}) {
  Result<LandmarkSequence> r = parseLandmarks(text, options);
  EXPECT_FALSE(r.ok()) << "expected an error for: " << text.substr(0, 200);
  return r.ok() ? std::string() : r.error();
}

// --- The real recording (tfjs-models hand-pose-detection test data) ---------

// Without the shared recordings their tests skip, and say which file is
// missing (tests/support/external_data.h).
TEST(LandmarksRealRecording, AnAbsentRecordingIsNamedInTheSkipMessage) {
  EXPECT_EQ(testing::externalFile("", "tfjs-asl-hand/asl_hand.full.json"), "");
  EXPECT_THAT(testing::missingExternalFile(""), HasSubstr("HANDSHAPE_EXTERNAL_DIR"));
  const std::string absent = testing::externalFile("/nonexistent", "tfjs-asl-hand/none.json");
  EXPECT_EQ(absent, "/nonexistent/tfjs-asl-hand/none.json");
  EXPECT_THAT(testing::missingExternalFile(absent), HasSubstr("no " + absent));
}

TEST(LandmarksRealRecording, WorldLandmarksLoadAsMetresWithAPlausibleHand) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(externalFile("asl_hand_3d.full.json"));
  Result<LandmarkSequence> r = readLandmarksFile(externalFile("asl_hand_3d.full.json"));
  ASSERT_TRUE(r.ok()) << r.error();
  const LandmarkSequence& seq = r.value();
  EXPECT_EQ(seq.units, LandmarkUnits::WorldMetres);
  ASSERT_EQ(seq.frames.size(), 325u);
  for (std::size_t f = 0; f < seq.frames.size(); ++f) {
    const LandmarkFrame& fr = seq.frames[f];
    ASSERT_EQ(fr.presentCount(), kLandmarkCount) << "frame " << f;
    // An adult palm: wrist to middle MCP 6-13 cm, index to pinky MCP 4-10 cm
    // (ANSUR II hand length 17-21 cm, breadth 7.5-9.5 cm).
    const auto at = [&](Landmark l) { return fr.points[index(l)]; };
    const double palm = (at(Landmark::MiddleMcp) - at(Landmark::Wrist)).norm();
    const double breadth = (at(Landmark::PinkyMcp) - at(Landmark::IndexMcp)).norm();
    EXPECT_GT(palm, 0.06) << "frame " << f;
    EXPECT_LT(palm, 0.13) << "frame " << f;
    EXPECT_GT(breadth, 0.04) << "frame " << f;
    EXPECT_LT(breadth, 0.10) << "frame " << f;
    // MediaPipe world landmarks are hand-centred: the centroid is near 0.
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& p : fr.points) centroid += p / kLandmarkCount;
    EXPECT_LT(centroid.norm(), 0.05) << "frame " << f;
  }
}

TEST(LandmarksRealRecording, ImageLandmarksLoadAsPixelsInsideTheVideoFrame) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(externalFile("asl_hand.full.json"));
  Result<LandmarkSequence> r = readLandmarksFile(externalFile("asl_hand.full.json"));
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value().units, LandmarkUnits::ImagePixels);
  ASSERT_EQ(r.value().frames.size(), 325u);
  for (const LandmarkFrame& fr : r.value().frames) {
    ASSERT_EQ(fr.presentCount(), kLandmarkCount);
    for (const Vec3& p : fr.points) {  // the video is 620 x 1080
      EXPECT_GE(p.x(), 0);
      EXPECT_LE(p.x(), 620);
      EXPECT_GE(p.y(), 0);
      EXPECT_LE(p.y(), 1080);
    }
  }
}

TEST(LandmarksRealRecording, TruncatedRecordingIsAnErrorNamingTheByte) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(externalFile("asl_hand_3d.full.json"));
  Result<std::string> text = readTextFile(externalFile("asl_hand_3d.full.json"));
  ASSERT_TRUE(text.ok()) << text.error();
  const std::string half = text.value().substr(0, text.value().size() / 2);
  EXPECT_THAT(errorOf(half), HasSubstr("invalid JSON at byte"));
}

// --- Shapes ------------------------------------------------------------------

TEST(LandmarksRead, OneTfjsFrameIsOneFrameOfPoints) {
  Result<LandmarkSequence> r = landmarksFromJson(pointArrays());
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value().frames.size(), 1u);
  EXPECT_EQ(r.value().frames[0].points[4], Vec3(4e-3, 8e-3, 12e-3));
  EXPECT_EQ(r.value().frames[0].confidence[4], 1.0);
}

TEST(LandmarksRead, LegacyMediaPipeResultGivesWorldMetresAndHandedness) {
  const json result = {{"multiHandLandmarks", {pointObjects(0.5)}},
                       {"multiHandWorldLandmarks", {pointObjects()}},
                       {"multiHandedness", {{{"index", 1}, {"score", 0.93}, {"label", "Right"}}}}};
  Result<LandmarkSequence> r = landmarksFromJson(result);
  ASSERT_TRUE(r.ok()) << r.error();
  const LandmarkSequence& seq = r.value();
  EXPECT_EQ(seq.units, LandmarkUnits::WorldMetres);
  ASSERT_EQ(seq.frames.size(), 1u);
  EXPECT_EQ(seq.frames[0].points[20], Vec3(20e-3, 40e-3, 60e-3));
  ASSERT_TRUE(seq.frames[0].handedness.has_value());
  EXPECT_EQ(*seq.frames[0].handedness, Side::Right);
  EXPECT_DOUBLE_EQ(seq.frames[0].handedness_score, 0.93);
  EXPECT_EQ(seq.handedness, Side::Right);
  // MediaPipe's unset visibility (0) must not read as "absent".
  EXPECT_EQ(seq.frames[0].presentCount(), kLandmarkCount);

  Result<LandmarkSequence> image = landmarksFromJson(result, {.space = LandmarkSpace::Image});
  ASSERT_TRUE(image.ok()) << image.error();
  EXPECT_EQ(image.value().units, LandmarkUnits::ImageNormalized);
  EXPECT_DOUBLE_EQ(image.value().frames[0].points[0].x(), 0.5);
}

TEST(LandmarksRead, PythonProtobufJsonAndTasksResultsRead) {
  const json python = {
      {"multi_hand_world_landmarks", {{{"landmark", pointObjects()}}}},
      {"multi_handedness",
       {{{"classification", {{{"index", 0}, {"score", 0.8}, {"label", "Left"}}}}}}}};
  Result<LandmarkSequence> p = landmarksFromJson(python);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p.value().frames[0].handedness, Side::Left);
  EXPECT_EQ(p.value().frames[0].points[1], Vec3(1e-3, 2e-3, 3e-3));

  const json tasks = {{"landmarks", {pointObjects(0.2)}},
                      {"worldLandmarks", {pointObjects()}},
                      {"handedness", {{{{"categoryName", "Right"}, {"score", 0.7}}}}}};
  Result<LandmarkSequence> t = landmarksFromJson(tasks);
  ASSERT_TRUE(t.ok()) << t.error();
  EXPECT_EQ(t.value().units, LandmarkUnits::WorldMetres);
  EXPECT_EQ(t.value().frames[0].handedness, Side::Right);
}

TEST(LandmarksRead, ResultsOverTimeWithANoHandFrameAndTwoHands) {
  const json left = {{"index", 0}, {"score", 0.9}, {"label", "Left"}};
  const json right = {{"index", 1}, {"score", 0.9}, {"label", "Right"}};
  const json frames = json::array({
      {{"multiHandWorldLandmarks", {pointObjects(0.0), pointObjects(1.0)}},
       {"multiHandedness", {left, right}}},
      {{"multiHandWorldLandmarks", json::array()}, {"multiHandedness", json::array()}},
      {{"multiHandWorldLandmarks", {pointObjects(1.0)}}, {"multiHandedness", {right}}},
  });
  Result<LandmarkSequence> first = landmarksFromJson(frames);
  ASSERT_TRUE(first.ok()) << first.error();
  ASSERT_EQ(first.value().frames.size(), 3u);
  EXPECT_TRUE(first.value().frames[0].handPresent());
  EXPECT_DOUBLE_EQ(first.value().frames[0].points[0].x(), 0.0);
  EXPECT_FALSE(first.value().frames[1].handPresent());
  EXPECT_EQ(first.value().frames[1].confidence[0], 0.0);
  EXPECT_DOUBLE_EQ(first.value().frames[2].points[0].x(), 1.0);
  EXPECT_FALSE(first.value().handedness.has_value()) << "frames disagree: Left, then Right";

  Result<LandmarkSequence> by_label = landmarksFromJson(frames, {.hand_label = Side::Right});
  ASSERT_TRUE(by_label.ok()) << by_label.error();
  EXPECT_DOUBLE_EQ(by_label.value().frames[0].points[0].x(), 1.0);
  EXPECT_DOUBLE_EQ(by_label.value().frames[2].points[0].x(), 1.0);
  EXPECT_EQ(by_label.value().handedness, Side::Right);
}

TEST(LandmarksRead, NullPointsAndNullFramesAreMissing) {
  json frame = pointArrays();
  frame[0] = nullptr;
  frame[7] = nullptr;
  const json seq = json::array({frame, nullptr, pointArrays()});
  Result<LandmarkSequence> r = landmarksFromJson(seq);
  ASSERT_TRUE(r.ok()) << r.error();
  ASSERT_EQ(r.value().frames.size(), 3u);
  EXPECT_EQ(r.value().frames[0].presentCount(), 19);
  EXPECT_FALSE(r.value().frames[0].present[7]);
  EXPECT_EQ(r.value().frames[0].confidence[7], 0.0);
  EXPECT_FALSE(r.value().frames[1].handPresent());
  EXPECT_EQ(r.value().frames[2].presentCount(), 21);
}

TEST(LandmarksRead, DeclaredUnitsOverrideInferenceAndContradictionsAreErrors) {
  Result<LandmarkSequence> r =
      landmarksFromJson(pointArrays(), {.units = LandmarkUnits::ImageNormalized});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r.value().units, LandmarkUnits::ImageNormalized);

  const json result = {{"multiHandWorldLandmarks", {pointObjects()}}};
  Result<LandmarkSequence> bad = landmarksFromJson(result, {.units = LandmarkUnits::ImagePixels});
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.error(), HasSubstr("world_m"));
}

// --- Writing -----------------------------------------------------------------

LandmarkSequence modelSequence() {
  const HandModel& model = HandModel::standard();
  LandmarkSequence seq;
  seq.fps = 25;
  seq.handedness = Side::Right;
  HandshapeControls c;
  for (double bend : {0.0, 45.0, 120.0}) {
    for (Finger f : kFingers) c.finger(f).bend = bend;
    c.thumb.bend = bend / 2;
    HandPose pose;
    poseFromControls(model, c, pose);
    seq.frames.push_back(landmarkFrameFromPose(pose, Side::Right));
  }
  return seq;
}

TEST(LandmarksWrite, ModelLandmarksAreWrittenInMetres) {
  const HandModel& model = HandModel::standard();
  HandPose pose;
  poseFromControls(model, HandshapeControls{}, pose);
  const LandmarkFrame f = landmarkFrameFromPose(pose, Side::Right);
  for (std::size_t i = 0; i < f.points.size(); ++i)
    EXPECT_NEAR((f.points[i] * 1000.0 - pose.landmarks[i]).norm(), 0.0, 1e-12);
  // The model's middle finger MCP sits 0.446 HL from the wrist (model-spec §3).
  EXPECT_NEAR(f.points[index(Landmark::MiddleMcp)].norm(), 0.446 * 0.190, 0.01);
}

TEST(LandmarksWrite, EveryShapeReadsBackToTheSamePoints) {
  const LandmarkSequence seq = modelSequence();
  for (LandmarkShape shape :
       {LandmarkShape::MediaPipe, LandmarkShape::Arrays, LandmarkShape::Envelope}) {
    Result<json> written = landmarksToJson(seq, {.shape = shape});
    ASSERT_TRUE(written.ok()) << written.error();
    Result<LandmarkSequence> back = parseLandmarks(written.value().dump());
    ASSERT_TRUE(back.ok()) << back.error();
    EXPECT_EQ(back.value().units, LandmarkUnits::WorldMetres);
    ASSERT_EQ(back.value().frames.size(), seq.frames.size());
    for (std::size_t f = 0; f < seq.frames.size(); ++f)
      for (std::size_t i = 0; i < seq.frames[f].points.size(); ++i)
        EXPECT_EQ(back.value().frames[f].points[i], seq.frames[f].points[i]);
    if (shape != LandmarkShape::Arrays) {
      EXPECT_EQ(back.value().handedness, Side::Right);
    }
  }
}

TEST(LandmarksWrite, MediaPipeShapeUsesTheResultKeys) {
  Result<json> j = landmarksToJson(modelSequence(), {.shape = LandmarkShape::MediaPipe});
  ASSERT_TRUE(j.ok()) << j.error();
  const json& frame = j.value()[0];
  ASSERT_TRUE(frame.contains("multiHandWorldLandmarks"));
  EXPECT_EQ(frame["multiHandWorldLandmarks"][0].size(), 21u);
  EXPECT_TRUE(frame["multiHandWorldLandmarks"][0][4].contains("x"));
  EXPECT_EQ(frame["multiHandedness"][0]["label"], "Right");
}

TEST(LandmarksWrite, SingleFrameWritesNoFrameList) {
  LandmarkSequence seq = modelSequence();
  seq.frames.resize(1);
  Result<json> arrays =
      landmarksToJson(seq, {.shape = LandmarkShape::Arrays, .single_frame = true});
  ASSERT_TRUE(arrays.ok());
  EXPECT_EQ(arrays.value().size(), 21u);
  EXPECT_TRUE(arrays.value()[0][0].is_number());
  Result<LandmarkSequence> back = landmarksFromJson(arrays.value());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back.value().frames.size(), 1u);
}

TEST(LandmarksWrite, EnvelopeKeepsMissingPointsConfidenceAndFps) {
  LandmarkSequence seq = modelSequence();
  seq.frames[0].present[3] = false;
  seq.frames[0].confidence[3] = 0;
  seq.frames[1].confidence[8] = 0.25;
  seq.frames[2] = LandmarkFrame{};  // no hand
  Result<json> j = landmarksToJson(seq, {.shape = LandmarkShape::Envelope});
  ASSERT_TRUE(j.ok()) << j.error();
  EXPECT_EQ(j.value()["format"], "handshape-landmarks/1");
  Result<LandmarkSequence> back = parseLandmarks(j.value().dump(2));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back.value().fps, 25.0);
  EXPECT_FALSE(back.value().frames[0].present[3]);
  EXPECT_EQ(back.value().frames[0].presentCount(), 20);
  EXPECT_DOUBLE_EQ(back.value().frames[1].confidence[8], 0.25);
  EXPECT_FALSE(back.value().frames[2].handPresent());
}

TEST(LandmarksWrite, EnvelopeKeepsTheArmPoints) {
  LandmarkSequence seq = modelSequence();
  ArmLandmarks arm;
  arm.elbow.position = Vec3(0.01, -0.25, 0.03);  // metres, as the hand's
  arm.elbow.confidence = 1;
  arm.shoulder.position = Vec3(0.015, -0.4, -0.26);
  arm.shoulder.confidence = 0.5;
  seq.frames[1].arm = arm;
  Result<json> j = landmarksToJson(seq, {.shape = LandmarkShape::Envelope});
  ASSERT_TRUE(j.ok()) << j.error();
  ASSERT_TRUE(j.value().contains("arm"));
  EXPECT_TRUE(j.value()["arm"][0].is_null());
  EXPECT_FALSE(j.value()["arm"][1].contains("other_shoulder"));
  Result<LandmarkSequence> back = parseLandmarks(j.value().dump());
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_FALSE(back.value().frames[0].arm.has_value());
  ASSERT_TRUE(back.value().frames[1].arm.has_value());
  const ArmLandmarks& b = *back.value().frames[1].arm;
  EXPECT_EQ(b.elbow.position, arm.elbow.position);
  EXPECT_EQ(b.elbow.confidence, 1.0);
  EXPECT_EQ(b.shoulder.position, arm.shoulder.position);
  EXPECT_EQ(b.shoulder.confidence, 0.5);
  EXPECT_FALSE(b.other_shoulder.present());
  // Metres to millimetres: the arm scales with the hand.
  const LandmarkSequence mm = convertUnits(back.value(), LandmarkUnits::ModelMillimetres);
  EXPECT_NEAR(mm.frames[1].arm->elbow.position.y(), -250.0, 1e-9);
  // Without arm points the envelope has no "arm".
  Result<json> plain = landmarksToJson(modelSequence(), {.shape = LandmarkShape::Envelope});
  ASSERT_TRUE(plain.ok());
  EXPECT_FALSE(plain.value().contains("arm"));
  // Errors name the frame and the point.
  json bad = j.value();
  bad["arm"][1]["elbow"] = json::array({1, 2});
  Result<LandmarkSequence> short_point = parseLandmarks(bad.dump());
  ASSERT_FALSE(short_point.ok());
  EXPECT_NE(short_point.error().find("arm, frame 1, elbow"), std::string::npos)
      << short_point.error();
  bad["arm"] = json::array({nullptr});
  EXPECT_FALSE(parseLandmarks(bad.dump()).ok());
}

TEST(LandmarksWrite, PixelsCannotBeWrittenAsMediaPipeResults) {
  LandmarkSequence seq = modelSequence();
  seq.units = LandmarkUnits::ImagePixels;
  Result<json> j = landmarksToJson(seq, {.shape = LandmarkShape::MediaPipe});
  ASSERT_FALSE(j.ok());
  EXPECT_THAT(j.error(), HasSubstr("image_px"));
}

TEST(LandmarksUnits, MetresAndMillimetresConvertBothWays) {
  const LandmarkSequence m = modelSequence();
  const LandmarkSequence mm = convertUnits(m, LandmarkUnits::ModelMillimetres);
  EXPECT_EQ(mm.units, LandmarkUnits::ModelMillimetres);
  EXPECT_NEAR(mm.frames[1].points[8].x(), m.frames[1].points[8].x() * 1000, 1e-12);
  const LandmarkSequence back = convertUnits(mm, LandmarkUnits::WorldMetres);
  EXPECT_NEAR((back.frames[1].points[8] - m.frames[1].points[8]).norm(), 0.0, 1e-15);
  for (LandmarkUnits u : {LandmarkUnits::WorldMetres, LandmarkUnits::ImagePixels,
                          LandmarkUnits::ImageNormalized, LandmarkUnits::ModelMillimetres})
    EXPECT_EQ(landmarkUnitsFromName(name(u)), u);
}

// --- Malformed input ---------------------------------------------------------

json sequenceOf(int frames) {
  json seq = json::array();
  for (int i = 0; i < frames; ++i) seq.push_back(pointArrays());
  return seq;
}

TEST(LandmarksMalformed, ShortPointNamesFrameAndLandmark) {
  json seq = sequenceOf(14);
  seq[12][4] = {0.1, 0.2};
  EXPECT_THAT(errorOf(seq.dump()),
              HasSubstr("frame 12, landmark 4 (thumb_tip): expected 3 numbers [x, y, z], got 2"));
}

TEST(LandmarksMalformed, WrongTypesNameTheCoordinate) {
  json seq = sequenceOf(3);
  seq[2][9][1] = "0.3";
  EXPECT_THAT(errorOf(seq.dump()),
              HasSubstr("frame 2, landmark 9 (middle_mcp): y: expected a number, got string"));
  seq = sequenceOf(3);
  seq[1][0] = true;
  EXPECT_THAT(errorOf(seq.dump()), HasSubstr("frame 1, landmark 0 (wrist): expected [x, y, z]"));
  const json obj = {{"multiHandWorldLandmarks", {pointObjects()}}};
  json bad = obj;
  bad["multiHandWorldLandmarks"][0][5].erase("z");
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("frame 0, landmark 5 (index_mcp): missing \"z\""));
  bad = obj;
  bad["multiHandWorldLandmarks"] = "none";
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("expected a list of hands, got string"));
  bad = obj;
  bad["multiHandedness"] = {{{"label", "Both"}}};
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("expected \"Left\" or \"Right\""));
  EXPECT_THAT(errorOf("42"), HasSubstr("expected a JSON array or object"));
  EXPECT_THAT(errorOf(R"({"foo": 1})"), HasSubstr("keys: foo"));
  EXPECT_THAT(
      errorOf(R"([1, 2, 3])"),
      HasSubstr(
          "frame 0: expected a list of 21 landmarks or a MediaPipe result object, got number"));
  EXPECT_THAT(errorOf(R"([[[1, 2, 3]], "x"])"), HasSubstr("frame 0: expected 21 landmarks, got 1"));
}

TEST(LandmarksMalformed, TwentyLandmarksIsAnError) {
  json seq = sequenceOf(5);
  seq[3] = pointArrays(20);
  EXPECT_THAT(errorOf(seq.dump()), HasSubstr("frame 3: expected 21 landmarks, got 20"));
  EXPECT_THAT(errorOf(pointArrays(20).dump()), HasSubstr("frame 0: expected 21 landmarks, got 20"));
  EXPECT_THAT(errorOf(pointArrays(22).dump()), HasSubstr("expected 21 landmarks, got 22"));
}

TEST(LandmarksMalformed, NonFiniteNumbersAreNamed) {
  // Python's json.dump writes these bare literals; they are not JSON.
  for (const char* literal : {"NaN", "Infinity", "-Infinity"}) {
    std::string text = sequenceOf(3).dump();
    json seq = sequenceOf(3);
    seq[1][2][0] = "@";
    text = seq.dump();
    text.replace(text.find("\"@\""), 3, literal);
    EXPECT_THAT(errorOf(text), HasSubstr(std::string("frame 1, landmark 2 (thumb_mcp): x is not a "
                                                     "finite number (") +
                                         literal + ")"));
  }
  // Inside a string a literal is just text and is not rewritten.
  const std::string in_string = R"({"format": "NaN", "frames": []})";
  EXPECT_THAT(errorOf(in_string), HasSubstr("format: unsupported \"NaN\""));
  // Too large for a double.
  EXPECT_THAT(errorOf("[[1e999, 0, 0]]"), HasSubstr("number overflow"));
  // A NaN that reached a json value another way (not through text).
  json seq = sequenceOf(1);
  seq[0][3][2] = std::nan("");
  Result<LandmarkSequence> r = landmarksFromJson(seq);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("frame 0, landmark 3 (thumb_ip): z"));
}

TEST(LandmarksMalformed, EmptyAndTruncatedInputs) {
  EXPECT_THAT(errorOf(""), HasSubstr("invalid JSON at byte 1"));
  EXPECT_THAT(errorOf("[]"), HasSubstr("no frames"));
  EXPECT_THAT(errorOf("{}"), HasSubstr("keys: none"));
  EXPECT_THAT(errorOf("[[[0.1, 0.2, 0.3], [0.1, 0.2"), HasSubstr("invalid JSON at byte"));
}

TEST(LandmarksMalformed, EnvelopeErrors) {
  const json good = {
      {"format", "handshape-landmarks/1"}, {"units", "world_m"}, {"frames", {pointArrays()}}};
  ASSERT_TRUE(landmarksFromJson(good).ok());
  json bad = good;
  bad.erase("frames");
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("frames: missing"));
  bad = good;
  bad["frames"] = json::array();
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("frames: no frames"));
  bad = good;
  bad["units"] = "cm";
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("units: unknown \"cm\""));
  bad = good;
  bad.erase("units");
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("units: missing"));
  bad = good;
  bad["fps"] = -25;
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("fps: must be positive"));
  bad = good;
  bad["format"] = "handshape-landmarks/9";
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("format: unsupported"));
  bad = good;
  bad["extra"] = 1;
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("extra: unknown field"));
  bad = good;
  bad["confidence"] = json::array({json::array({2.0})});
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("confidence, frame 0: expected 21 numbers"));
  bad = good;
  json c = json::array();
  for (int i = 0; i < 21; ++i) c.push_back(i == 6 ? 1.5 : 1.0);
  bad["confidence"] = json::array({c});  // not {c}: clang reads that as a copy of c
  EXPECT_THAT(errorOf(bad.dump()),
              HasSubstr("frame 0, landmark 6 (index_pip): expected a value in [0, 1]"));
  bad = good;
  bad["landmark_names"] = {"a"};
  EXPECT_THAT(errorOf(bad.dump()), HasSubstr("landmark_names"));
}

TEST(LandmarksMalformed, MixedFrameKindsAndMissingWorldKey) {
  const json result = {{"multiHandWorldLandmarks", {pointObjects()}}};
  EXPECT_THAT(errorOf(json::array({result, pointArrays()}).dump()),
              HasSubstr("frame 1: a bare landmark list among MediaPipe result objects"));
  const json image_only = {{"multiHandLandmarks", {pointObjects()}}};
  EXPECT_THAT(errorOf(json::array({result, image_only}).dump()),
              HasSubstr("frame 1: no world landmarks"));
}

TEST(LandmarksMalformed, MissingFileNamesThePath) {
  Result<LandmarkSequence> r = readLandmarksFile("/nonexistent/landmarks.json");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.error(), HasSubstr("/nonexistent/landmarks.json"));
}

}  // namespace
}  // namespace handshape
