// MediaPipe Holistic JSON: tests/data/holistic/mediapipe_holistic.json is 12
// frames of the shared MediaPipe Holistic `.pose` recording converted by
// holisticJsonFromPose; read back it gives the hands (the recording shows the
// right one only), their sides and arm points as the `.pose` file does, and
// fits to the same controls, wrist angles and nearest shapes. Both hands with
// their sides and arms from synthetic frames in each accepted shape; errors
// naming the frame and the field.
#include "handshape/formats/holistic_json.h"

#include "handshape/core/file_io.h"
#include "handshape/fitting/fitter.h"
#include "handshape/fitting/nearest_handshape.h"
#include "handshape/fitting/observations.h"
#include "handshape/formats/json_text.h"
#include "handshape/formats/landmarks.h"
#include "handshape/library/handshape_library.h"

#include <gtest/gtest.h>

#include "support/external_data.h"
#include <cstdlib>
#include <string>
#include <vector>

namespace handshape {
namespace {

using json = nlohmann::json;

// Frames [kDataFirst, kDataFirst + kDataFrames) of the shared recording are
// the test data: three frames before the right hand appears (frame 9), then
// nine with it. The recording never shows the left hand (nor does
// mediapipe_long.pose): both files read it as absent.
constexpr std::size_t kDataFirst = 6;
constexpr std::size_t kDataFrames = 12;
// Coordinates go float32 pixels -> double normalised -> float32 pixels: one
// float rounding of a pixel value below 2048 is under 1.3e-4 px.
constexpr double kPixelTolerance = 1e-3;
// Fits of landmarks that agree to kPixelTolerance: the solver's own
// convergence dominates (measured: at most 1e-4 degrees on these frames).
constexpr double kControlToleranceDeg = 0.01;
constexpr double kWristToleranceDeg = 0.01;

std::string sharedPose() {
  return testing::externalFile(HANDSHAPE_EXTERNAL_DIR, "pose-format/mediapipe.pose");
}
std::string dataFile() {
  return std::string(HANDSHAPE_TEST_DATA_DIR) + "/holistic/mediapipe_holistic.json";
}

// Frames [first, first + count) of a .pose file, as a file of them would
// hold them.
PoseFile someFrames(const PoseFile& file, std::size_t first, std::size_t count) {
  PoseFile out = file;
  out.frames = count;
  const std::size_t per_frame = file.people * file.header.totalPoints();
  const auto at = [](std::size_t i) { return static_cast<std::ptrdiff_t>(i); };
  out.data.assign(file.data.begin() + at(first * per_frame * file.header.dims),
                  file.data.begin() + at((first + count) * per_frame * file.header.dims));
  out.confidence.assign(file.confidence.begin() + at(first * per_frame),
                        file.confidence.begin() + at((first + count) * per_frame));
  return out;
}

struct HandFits {
  std::vector<HandFit> fits;
  std::vector<std::string> nearest;
};

HandFits fitHand(const LandmarkSequence& hand, Side side) {
  const HandModel& model = HandModel::standard();
  HandPose rest;
  poseFromControls(model, HandshapeControls{}, rest);
  const LandmarkFrame f = landmarkFrameFromPose(rest, Side::Right, LandmarkUnits::ModelMillimetres);
  Result<ImageHandScale> scale = imageHandScale(hand, (f.points[9] - f.points[0]).norm());
  EXPECT_TRUE(scale.ok()) << (scale ? "" : scale.error());
  if (!scale) return {};
  FitOptions options = FitOptions::mediaPipe();
  options.side = side;
  const Fitter fitter(model, options);
  HandFits out;
  out.fits =
      fitSequence(fitter, observedLandmarks(scaledToWorldMetres(hand, scale.value().mm_per_unit)));
  std::vector<NamedHandshape> shapes;
  for (const LibraryEntry& e : HandshapeLibrary::builtin().entries())
    shapes.emplace_back(e.displayName(), e.handshape.controls);
  const HandshapeMatcher matcher(model, shapes);
  for (const HandFit& fit : out.fits)
    out.nearest.push_back(fit.report.usable() ? matcher.nearest(fit.controls).front().name : "");
  return out;
}

TEST(HolisticJson, TestDataIsFrames6To17OfTheSharedRecording) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(sharedPose());
  Result<PoseFile> pose = readPoseFile(sharedPose());
  ASSERT_TRUE(pose.ok()) << pose.error();
  Result<json> converted = holisticJsonFromPose(pose.value(), kDataFirst, kDataFrames);
  ASSERT_TRUE(converted.ok()) << converted.error();
  // HANDSHAPE_WRITE_TEST_DATA=1 (re)writes the file (tests/data/README.md).
  if (std::getenv("HANDSHAPE_WRITE_TEST_DATA") != nullptr) {
    ASSERT_TRUE(writeFileAtomic(dataFile(), converted.value().dump() + "\n").ok());
  }
  Result<std::string> text = readTextFile(dataFile(), kMaxHolisticFileBytes);
  ASSERT_TRUE(text.ok()) << text.error();
  Result<json> stored = parseJson(text.value());
  ASSERT_TRUE(stored.ok()) << stored.error();
  EXPECT_EQ(stored.value(), converted.value());  // doubles print round-trip exact
}

TEST(HolisticJson, ConvertedFramesReadAndFitAsThePoseFileBothHands) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(sharedPose());
  Result<PoseFile> pose = readPoseFile(sharedPose());
  ASSERT_TRUE(pose.ok()) << pose.error();
  const PoseFile direct = someFrames(pose.value(), kDataFirst, kDataFrames);
  Result<HolisticFile> holistic = readHolisticJsonFile(dataFile());
  ASSERT_TRUE(holistic.ok()) << holistic.error();
  EXPECT_TRUE(holistic.value().image_size);
  EXPECT_EQ(holistic.value().pose.header.width, direct.header.width);
  EXPECT_EQ(holistic.value().pose.header.height, direct.header.height);
  EXPECT_DOUBLE_EQ(holistic.value().pose.fps, direct.fps);
  ASSERT_EQ(holistic.value().pose.frames, kDataFrames);

  int fitted_with_arm = 0;
  for (Side side : {Side::Left, Side::Right}) {
    SCOPED_TRACE(std::string(name(side)));
    Result<LandmarkSequence> a = poseHandLandmarks(direct, side);
    Result<LandmarkSequence> b = poseHandLandmarks(holistic.value().pose, side);
    ASSERT_TRUE(a.ok()) << a.error();
    ASSERT_TRUE(b.ok()) << b.error();
    if (side == Side::Left) {  // never detected in the recording: absent in both
      for (std::size_t f = 0; f < kDataFrames; ++f) {
        EXPECT_FALSE(a.value().frames[f].handPresent());
        EXPECT_FALSE(b.value().frames[f].handPresent());
      }
      continue;
    }
    EXPECT_EQ(b.value().handedness, side);
    ASSERT_EQ(a.value().frames.size(), b.value().frames.size());
    int present = 0;
    for (std::size_t f = 0; f < kDataFrames; ++f) {
      const LandmarkFrame& fa = a.value().frames[f];
      const LandmarkFrame& fb = b.value().frames[f];
      ASSERT_EQ(fa.present, fb.present) << "frame " << f;
      for (std::size_t i = 0; i < kLandmarkCount; ++i) {
        if (!fa.present[i]) continue;
        ++present;
        EXPECT_LE((fa.points[i] - fb.points[i]).norm(), kPixelTolerance) << f << "/" << i;
        EXPECT_DOUBLE_EQ(fa.confidence[i], fb.confidence[i]);
      }
      ASSERT_EQ(fa.arm.has_value(), fb.arm.has_value()) << "frame " << f;
      if (!fa.arm) continue;
      for (const auto& [pa, pb] : {std::pair{&fa.arm->elbow, &fb.arm->elbow},
                                   {&fa.arm->shoulder, &fb.arm->shoulder},
                                   {&fa.arm->other_shoulder, &fb.arm->other_shoulder}}) {
        ASSERT_EQ(pa->present(), pb->present());
        EXPECT_NEAR(pa->confidence, pb->confidence, 1e-6);
        if (pa->present()) {
          EXPECT_LE((pa->position - pb->position).norm(), kPixelTolerance);
        }
      }
    }
    EXPECT_GT(present, 0) << "the data frames must show this hand";

    const HandFits fa = fitHand(a.value(), side), fb = fitHand(b.value(), side);
    ASSERT_EQ(fa.fits.size(), fb.fits.size());
    for (std::size_t f = 0; f < fa.fits.size(); ++f) {
      ASSERT_EQ(fa.fits[f].report.usable(), fb.fits[f].report.usable()) << "frame " << f;
      if (!fa.fits[f].report.usable()) continue;
      for (int c = 0; c < kControlCount; ++c)
        EXPECT_NEAR(get(fa.fits[f].controls, static_cast<Control>(c)),
                    get(fb.fits[f].controls, static_cast<Control>(c)), kControlToleranceDeg)
            << "frame " << f << ", " << name(static_cast<Control>(c));
      EXPECT_EQ(fa.nearest[f], fb.nearest[f]) << "frame " << f;
      ASSERT_EQ(fa.fits[f].arm.has_value(), fb.fits[f].arm.has_value()) << "frame " << f;
      if (!fa.fits[f].arm) continue;
      ++fitted_with_arm;
      EXPECT_NEAR(fa.fits[f].arm->unclamped.flexion, fb.fits[f].arm->unclamped.flexion,
                  kWristToleranceDeg);
      EXPECT_NEAR(fa.fits[f].arm->unclamped.deviation, fb.fits[f].arm->unclamped.deviation,
                  kWristToleranceDeg);
    }
  }
  EXPECT_GT(fitted_with_arm, 0) << "the wrist angles must be fitted in some frame";
}

// One synthetic frame: pose points i at (i/100, i/200, i/1000), hands at
// (0.5 + i/100, ...) with a distinct offset per side.
json point(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json poseList() {
  json list = json::array();
  for (int i = 0; i < 33; ++i) {
    json p = point(i / 100.0, i / 200.0, i / 1000.0);
    p["visibility"] = 0.9;
    list.push_back(p);
  }
  return list;
}
json handList(double offset) {
  json list = json::array();
  for (int i = 0; i < 21; ++i)
    list.push_back(point(offset + i / 100.0, 0.5 + i / 100.0, i / 1000.0));
  return list;
}
json frame() {
  return {{"poseLandmarks", poseList()},
          {"leftHandLandmarks", handList(0.1)},
          {"rightHandLandmarks", handList(0.6)},
          {"faceLandmarks", json::array({point(0, 0, 0)})}};  // ignored
}

TEST(HolisticJson, ReadsEachShapeWithTheSidesAndTheArm) {
  const json one = frame();
  json tasks = frame();  // the Tasks HolisticLandmarker: a list per person
  for (const char* k : {"poseLandmarks", "leftHandLandmarks", "rightHandLandmarks"})
    tasks[k] = json::array({tasks[k]});
  json python = json::object();  // the Python names, protobuf JSON lists
  python["pose_landmarks"] = {{"landmark", poseList()}};
  python["left_hand_landmarks"] = {{"landmark", handList(0.1)}};
  python["right_hand_landmarks"] = {{"landmark", handList(0.6)}};
  const json wrapped = {
      {"fps", 25}, {"width", 640}, {"height", 480}, {"frames", json::array({one, nullptr})}};
  for (const json& value : {one, json::array({one}), tasks, python, wrapped}) {
    SCOPED_TRACE(value.dump().substr(0, 60));
    ASSERT_TRUE(looksLikeHolisticJson(value));
    Result<HolisticFile> file = holisticFromJson(value);
    ASSERT_TRUE(file.ok()) << file.error();
    const double w = file.value().image_size ? 640 : 1, h = file.value().image_size ? 480 : 1;
    for (Side side : {Side::Left, Side::Right}) {
      Result<LandmarkSequence> hand = poseHandLandmarks(file.value().pose, side);
      ASSERT_TRUE(hand.ok()) << hand.error();
      EXPECT_EQ(hand.value().handedness, side);
      const LandmarkFrame& f = hand.value().frames.front();
      ASSERT_EQ(f.presentCount(), 21);
      const double offset = side == Side::Left ? 0.1 : 0.6;
      EXPECT_NEAR(f.points[4].x(), (offset + 0.04) * w, 1e-4);
      EXPECT_NEAR(f.points[4].y(), 0.54 * h, 1e-4);
      EXPECT_DOUBLE_EQ(f.confidence[4], 1.0);  // hand visibility is not read
      // The arm: the side's elbow (13 left, 14 right) relative to the
      // body's wrist (15, 16), placed at the hand's wrist.
      ASSERT_TRUE(f.arm.has_value());
      ASSERT_TRUE(f.arm->elbow.present());
      EXPECT_NEAR(f.arm->elbow.confidence, 0.9, 1e-6);
      const int elbow = side == Side::Left ? 13 : 14;
      EXPECT_NEAR(f.arm->elbow.position.x(), f.points[0].x() + (elbow - (elbow + 2)) / 100.0 * w,
                  1e-4);
      if (value.contains("frames")) {
        ASSERT_EQ(hand.value().frames.size(), 2u);
        EXPECT_FALSE(hand.value().frames[1].handPresent());  // a null frame: nobody detected
      }
    }
    if (file.value().image_size) {
      EXPECT_DOUBLE_EQ(file.value().pose.fps, 25);
    }
  }
  // A hand that is null, [] or absent was not detected.
  json one_hand = frame();
  one_hand["leftHandLandmarks"] = nullptr;
  one_hand["rightHandLandmarks"] = json::array();
  Result<HolisticFile> none = holisticFromJson(one_hand);
  ASSERT_TRUE(none.ok()) << none.error();
  for (Side side : {Side::Left, Side::Right})
    EXPECT_FALSE(poseHandLandmarks(none.value().pose, side).value().frames[0].handPresent());
}

TEST(HolisticJson, HandLandmarkShapesAreNotHolistic) {
  const json hand = handList(0.1);
  for (const json& value :
       {json(hand), json::array({hand}), json{{"multiHandLandmarks", json::array({hand})}},
        json{{"format", "handshape-landmarks/1"}, {"frames", json::array()}},
        json{{"landmark", hand}}, json::array(), json::object()}) {
    EXPECT_FALSE(looksLikeHolisticJson(value)) << value.dump().substr(0, 60);
    EXPECT_FALSE(parseIfHolisticJson(value.dump()).has_value());
  }
  EXPECT_FALSE(parseIfHolisticJson("{\"poseLandmarks\": [").has_value());  // not JSON at all
  EXPECT_TRUE(parseIfHolisticJson(frame().dump()).has_value());
}

TEST(HolisticJson, ErrorsNameTheFrameAndTheField) {
  auto errorOf = [](const json& value) {
    Result<HolisticFile> r = holisticFromJson(value);
    return r ? std::string("(no error)") : r.error();
  };
  auto framesWith = [](const json& bad) {
    return json{{"frames", json::array({frame(), frame(), bad})}};
  };
  json short_hand = frame();
  short_hand["leftHandLandmarks"].erase(20);
  EXPECT_EQ(errorOf(framesWith(short_hand)),
            "frame 2, leftHandLandmarks: expected 21 landmarks, got 20");
  json long_pose = frame();
  long_pose["poseLandmarks"].push_back(point(0, 0, 0));
  EXPECT_EQ(errorOf(long_pose), "frame 0, poseLandmarks: expected 33 landmarks, got 34");
  json wrong_type = frame();
  wrong_type["rightHandLandmarks"] = 5;
  EXPECT_EQ(errorOf(wrong_type),
            "frame 0, rightHandLandmarks: expected a list of landmarks, got number");
  json string_x = frame();
  string_x["rightHandLandmarks"][3]["x"] = "0.5";
  EXPECT_EQ(errorOf(framesWith(string_x)),
            "frame 2, rightHandLandmarks[3].x: expected a number, got string");
  json no_z = frame();
  no_z["poseLandmarks"][15].erase("z");
  EXPECT_EQ(errorOf(no_z), "frame 0, poseLandmarks[15].z: missing");
  json bad_world = frame();
  bad_world["za"] = json::array({point(0, 0, 0)});
  EXPECT_EQ(errorOf(bad_world), "frame 0, za: expected 33 landmarks, got 1");
  json not_object = json::array({frame(), 7});
  EXPECT_EQ(errorOf(not_object), "frame 1: expected a Holistic results object, got number");
  json both = frame();
  both["left_hand_landmarks"] = handList(0.1);
  EXPECT_EQ(errorOf(both),
            "frame 0: both leftHandLandmarks and left_hand_landmarks given; expected one");
  json width_only = framesWith(frame());
  width_only["width"] = 640;
  EXPECT_EQ(errorOf(width_only), "height: missing (the image size needs both width and height)");
  width_only["height"] = 0.5;
  EXPECT_EQ(errorOf(width_only),
            "height: expected a whole number of pixels in [1, 65535], got 0.5");
  json unknown = framesWith(frame());
  unknown["widht"] = 640;
  EXPECT_NE(errorOf(unknown).find("widht: unknown field"), std::string::npos) << errorOf(unknown);

  // Python's NaN literal, and text that is not JSON.
  std::string text = frame().dump();
  const std::string x = "\"x\":0.1";
  ASSERT_NE(text.find(x), std::string::npos);
  text.replace(text.find(x), x.size(), "\"x\":NaN");
  Result<HolisticFile> nan = parseHolisticJson(text);
  ASSERT_FALSE(nan.ok());
  EXPECT_NE(nan.error().find("frame 0, leftHandLandmarks[0].x: not a finite number"),
            std::string::npos)
      << nan.error();
  const std::string whole = framesWith(frame()).dump();
  Result<HolisticFile> cut = parseHolisticJson(whole.substr(0, whole.size() / 2));
  ASSERT_FALSE(cut.ok());
  EXPECT_NE(cut.error().find("byte"), std::string::npos) << cut.error();
}

}  // namespace
}  // namespace handshape
