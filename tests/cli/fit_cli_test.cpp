// `handshape fit`: landmarks written by `handshape export` come back as the
// handshape that made them; bad input is refused; the real recording in
// shared/external/tfjs-asl-hand fits frame by frame (docs/fitting-real.md).
#include "handshape/core/file_io.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/handshape_library.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/external_data.h"
#include "support/run_command.h"
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

namespace handshape {
namespace {

using testing::runCommand;
using testing::shellQuote;

const std::string kCli = HANDSHAPE_CLI;
const std::string kSource = HANDSHAPE_SOURCE;
const std::string kShapes = kSource + "/tests/data/fitting/named_handshapes.json";
const std::string kRealData =
    testing::externalFile(HANDSHAPE_EXTERNAL_DIR, "tfjs-asl-hand/asl_hand_3d.full.json");

class FitCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("handshape_fit_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  nlohmann::json readJson(const std::string& name) const {
    Result<std::string> r = readTextFile(path(name));
    return r.ok() ? nlohmann::json::parse(r.value(), nullptr, false) : nlohmann::json();
  }
  std::filesystem::path dir_;
};

TEST_F(FitCli, ExportedLandmarksFitBackToTheirHandshape) {
  const auto exported =
      runCommand(kCli + " export " + shellQuote(kSource + "/samples/letter_d.json") +
                 " --format landmarks -o " + shellQuote(path("d.json")));
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  // The export writes joint centres in MediaPipe's shape: fitted with
  // MediaPipe's palm offsets (the default for that shape) they are off by
  // those offsets, with `--palm-offsets none` exact.
  const auto tracker = runCommand(kCli + " fit " + shellQuote(path("d.json")) + " --shapes " +
                                  shellQuote(kShapes) + " -o " + shellQuote(path("tracker.json")));
  ASSERT_EQ(tracker.exit_code, 0) << tracker.err;
  const nlohmann::json by_tracker = readJson("tracker.json");
  EXPECT_EQ(by_tracker["palm_offsets"]["from"], "tracker");
  ASSERT_EQ(by_tracker["palm_offsets"]["per_hand_length"].size(), 6u);
  EXPECT_NE(by_tracker["palm_offsets"]["per_hand_length"][0][0].get<double>(), 0.0);
  EXPECT_GT(by_tracker["frames"][0]["report"]["residual_p95_mm"].get<double>(), 1.0);

  const auto fit =
      runCommand(kCli + " fit " + shellQuote(path("d.json")) + " --palm-offsets none --shapes " +
                 shellQuote(kShapes) + " -o " + shellQuote(path("fit.json")));
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_TRUE(fit.out.empty()) << "with -o nothing goes to standard output";
  const nlohmann::json out = readJson("fit.json");
  EXPECT_EQ(out["palm_offsets"]["from"], "none");
  for (const nlohmann::json& offset : out["palm_offsets"]["per_hand_length"])
    EXPECT_EQ(offset, nlohmann::json::array({0.0, 0.0, 0.0}));
  ASSERT_TRUE(out.is_object());
  EXPECT_EQ(out["format"], "handshape-fit/1");
  EXPECT_EQ(out["hand"], "right");
  ASSERT_EQ(out["frames"].size(), 1u);
  const nlohmann::json& frame = out["frames"][0];
  EXPECT_EQ(frame["report"]["termination"], "converged");
  EXPECT_EQ(frame["report"]["residual_mm"].size(), 21u);
  EXPECT_LT(frame["report"]["residual_p95_mm"].get<double>(), 0.5);
  EXPECT_EQ(frame["handshape"]["format"], "handshape/1");
  // The sample is the test set's "d": the nearest, at (almost) no distance.
  EXPECT_EQ(frame["nearest"][0]["name"], "d");
  EXPECT_LT(frame["nearest"][0]["distance_mm"].get<double>(), 0.5);
  EXPECT_EQ(frame["nearest"].size(), 3u);
}

TEST_F(FitCli, RefusesMissingFilesImageCoordinatesAndBadShapes) {
  const auto missing = runCommand(kCli + " fit " + shellQuote(path("nope.json")));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("Error loading"), std::string::npos) << missing.err;
  // Pixel coordinates have no metric scale.
  std::string pixels = "[";
  for (int i = 0; i < 21; ++i)
    pixels += std::string(i ? "," : "") + "[300, " + std::to_string(400 + i) + ", 0]";
  pixels += "]";
  ASSERT_TRUE(writeFileAtomic(path("px.json"), pixels).ok());
  const auto px = runCommand(kCli + " fit " + shellQuote(path("px.json")));
  EXPECT_EQ(px.exit_code, 1);
  EXPECT_NE(px.err.find("metric"), std::string::npos) << px.err;
  ASSERT_TRUE(writeFileAtomic(path("shapes.json"), "[]").ok());
  const auto shapes = runCommand(kCli + " fit " + shellQuote(path("px.json")) + " --shapes " +
                                 shellQuote(path("shapes.json")));
  EXPECT_EQ(shapes.exit_code, 1);
}

TEST_F(FitCli, RealRecordingFitsEveryFrameAndFindsTheLettersKIAndD) {
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(kRealData);
  const auto fit = runCommand(kCli + " fit " + shellQuote(kRealData) + " --compact -o " +
                              shellQuote(path("real.json")));
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const nlohmann::json out = readJson("real.json");
  ASSERT_TRUE(out.is_object());
  EXPECT_EQ(out["hand"], "right");  // inferred: a left hand's fit costs several times more
  EXPECT_EQ(out["summary"]["frames"], 325);
  EXPECT_EQ(out["summary"]["fitted"], 325);
  auto countNearest = [&](int first, int last, const std::string& name) {
    int n = 0;
    for (int f = first; f <= last; ++f)
      if (out["frames"][static_cast<std::size_t>(f)]["nearest"][0]["name"] == name) ++n;
    return n;
  };
  // README: roughly frames 55-80 show I.
  const int i_frames = countNearest(55, 80, "I");
  EXPECT_GE(i_frames, 23) << "of 26 frames";
  RecordProperty("i_frames_of_26", i_frames);
  // The README says frames 15-50 show H; the video shows K there (index up,
  // middle forward, thumb between them: docs/fitting-real.md has the frame
  // with MediaPipe's own landmarks).
  const int k_frames = countNearest(15, 50, "K");
  EXPECT_GE(k_frames, 30) << "of 36 frames";
  RecordProperty("k_frames_of_36", k_frames);
  // Frames 130-165 show D with middle, ring and pinky all curved onto the
  // thumb: the library's letter D (SLPAA's D, which folds ring and pinky
  // into the palm, is the entry folded_d; with only that D these frames come
  // out as O).
  const int d_frames = countNearest(130, 165, "D");
  EXPECT_GE(d_frames, 32) << "of 36 frames";
  RecordProperty("d_frames_of_36", d_frames);
  // "segments": the runs of frames with the same nearest shape, in order,
  // covering every fitted frame once; the letters held longest are K, I and D.
  const nlohmann::json& segments = out["segments"];
  ASSERT_TRUE(segments.is_array());
  std::size_t next = 0, longest_k = 0, longest_i = 0, longest_d = 0;
  for (const nlohmann::json& s : segments) {
    const std::size_t first = s["first"], last = s["last"];
    EXPECT_EQ(first, next) << s.dump();
    EXPECT_EQ(s["frames"].get<std::size_t>(), last - first + 1);
    for (std::size_t f = first; f <= last; ++f)
      EXPECT_EQ(out["frames"][f]["nearest"][0]["name"], s["name"]) << "frame " << f;
    if (s["name"] == "K") longest_k = std::max(longest_k, last - first + 1);
    if (s["name"] == "I") longest_i = std::max(longest_i, last - first + 1);
    if (s["name"] == "D") longest_d = std::max(longest_d, last - first + 1);
    next = last + 1;
  }
  EXPECT_EQ(next, 325u);
  EXPECT_GE(longest_k, 30u);
  EXPECT_GE(longest_i, 23u);
  EXPECT_GE(longest_d, 32u);
}

// `handshape fit FILE.pose`: the shared MediaPipe Holistic recording (image
// pixels, docs/fitting.md "Image coordinates") fits each detected hand, its
// side from the component; a cut file is an error naming the offset and
// writes nothing.
// A right hand posed on the model as the library's `id`, in its library
// orientation in the signer's space (the world: the camera's frame, x right,
// y down, z away; docs/fitting.md, "Orientation from the arm"), as an
// envelope in model millimetres; with `arm`, the elbow and shoulders placed
// by HandPose::forearm for the wrist angles `wrist`.
nlohmann::json letterEnvelope(const std::string& id, bool arm, const WristAngles& wrist) {
  const LibraryEntry* e = HandshapeLibrary::builtin().findId(id);
  EXPECT_NE(e, nullptr) << id;
  const HandOrientation o = e->handshape.orientation.value_or(HandOrientation{});
  Mat3 world_from_signer;
  world_from_signer << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  PoseOptions options;
  options.root = {world_from_signer * o.signerFromPalm(), Vec3(30, 80, 650)};
  options.wrist = wrist;
  HandPose pose;
  poseFromControls(HandModel::standard(), e->handshape.controls, pose, nullptr, options);
  nlohmann::json points = nlohmann::json::array();
  for (const Vec3& p : pose.landmarks) points.push_back({p.x(), p.y(), p.z()});
  nlohmann::json doc = {{"format", "handshape-landmarks/1"},
                        {"units", "model_mm"},
                        {"handedness", "right"},
                        {"frames", nlohmann::json::array({points})}};
  if (!arm) return doc;
  // Forearm 260 mm, the elbow bent 90°: the shoulder 300 mm from the elbow
  // on the thumb's side of the forearm (its +y, the reference of zero
  // rotation), the other shoulder 360 mm to the signer's left.
  const Vec3 z = pose.forearm.rotation.col(2);
  const Vec3 y = pose.forearm.rotation.col(1);
  const Vec3 elbow = pose.forearm.translation - 260.0 * z;
  const Vec3 shoulder = elbow + 300.0 * y;
  const Vec3 other = shoulder + 360.0 * (world_from_signer * Vec3::UnitX());
  doc["arm"] = nlohmann::json::array({{{"elbow", {elbow.x(), elbow.y(), elbow.z()}},
                                       {"shoulder", {shoulder.x(), shoulder.y(), shoulder.z()}},
                                       {"other_shoulder", {other.x(), other.y(), other.z()}}}});
  return doc;
}

// How close `handshape fit` reads the wrist angles of a noise-free frame,
// degrees: the fitted palm rotation's error (well under 0.1°) plus the
// output's rounding to 0.001.
constexpr double kCliWristDeg = 0.2;

TEST_F(FitCli, TheArmGivesTheWristAnglesAndTellsHFromU) {
  WristAngles wrist;
  wrist.flexion = 15;
  wrist.deviation = -10;
  wrist.forearm_rotation = 30;
  auto fitLetter = [&](const std::string& id, bool arm) {
    const std::string in = path(id + (arm ? "_arm" : "") + ".json");
    EXPECT_TRUE(writeFileAtomic(in, letterEnvelope(id, arm, wrist).dump()).ok());
    const std::string out = path(id + (arm ? "_arm" : "") + "_fit.json");
    const auto run = runCommand(kCli + " fit " + shellQuote(in) + " -o " + shellQuote(out));
    EXPECT_EQ(run.exit_code, 0) << run.err;
    Result<std::string> text = readTextFile(out);
    return text.ok() ? nlohmann::json::parse(text.value(), nullptr, false) : nlohmann::json();
  };
  for (const auto& [id, letter] :
       std::vector<std::pair<std::string, std::string>>{{"u", "U"}, {"h", "H"}}) {
    SCOPED_TRACE(id);
    const nlohmann::json with = fitLetter(id, true);
    ASSERT_TRUE(with.is_object());
    const nlohmann::json& frame = with["frames"][0];
    ASSERT_TRUE(frame.contains("arm"));
    const nlohmann::json& arm = frame["arm"];
    EXPECT_NEAR(arm["wrist"]["flexion"].get<double>(), wrist.flexion, kCliWristDeg);
    EXPECT_NEAR(arm["wrist"]["deviation"].get<double>(), wrist.deviation, kCliWristDeg);
    EXPECT_NEAR(arm["wrist"]["forearm_rotation"].get<double>(), wrist.forearm_rotation,
                kCliWristDeg);
    EXPECT_EQ(arm["clamped"], false);
    EXPECT_EQ(arm["signer_frame"], "shoulders");
    EXPECT_EQ(arm["orientation"]["fingers_name"], id == "h" ? "left" : "up");
    EXPECT_EQ(frame["nearest"][0]["name"], letter);
    EXPECT_TRUE(frame["nearest"][0].contains("orientation_deg"));
    EXPECT_EQ(with["segments"][0]["name"], letter);
    EXPECT_EQ(with["summary"]["arm"]["frames"], 1);
    EXPECT_EQ(with["summary"]["arm"]["clamped"], 0);

    // Without the arm: no arm block, and H reads as U, its handshape.
    const nlohmann::json without = fitLetter(id, false);
    ASSERT_TRUE(without.is_object());
    EXPECT_FALSE(without["frames"][0].contains("arm"));
    EXPECT_FALSE(without["summary"].contains("arm"));
    EXPECT_EQ(without["frames"][0]["nearest"][0]["name"], "U");
    EXPECT_FALSE(without["frames"][0]["nearest"][0].contains("orientation_deg"));
    // The hand's fit is the same with and without the arm.
    EXPECT_EQ(without["frames"][0]["handshape"], frame["handshape"]);
    EXPECT_EQ(without["frames"][0]["root"], frame["root"]);
  }
}

TEST_F(FitCli, PoseFileFitsEachDetectedHandWithSegments) {
  const std::string pose =
      testing::externalFile(HANDSHAPE_EXTERNAL_DIR, "pose-format/mediapipe.pose");
  HANDSHAPE_SKIP_WITHOUT_EXTERNAL_FILE(pose);
  const auto fit = runCommand(kCli + " fit " + shellQuote(pose) + " --compact -o " +
                              shellQuote(path("pose.json")));
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const nlohmann::json out = readJson("pose.json");
  ASSERT_TRUE(out.is_object());
  EXPECT_EQ(out["format"], "handshape-fit/1");
  ASSERT_TRUE(out["hands"].is_array());
  // The recording tracks the right hand only (the left is never detected).
  ASSERT_EQ(out["hands"].size(), 1u);
  EXPECT_EQ(out["absent_hands"], nlohmann::json::array({"left"}));
  const nlohmann::json& right = out["hands"][0];
  EXPECT_EQ(right["hand"], "right");
  EXPECT_EQ(right["hand_from"], "file");
  EXPECT_EQ(right["component"], "RIGHT_HAND_LANDMARKS");
  EXPECT_EQ(right["units"], "image_px");
  const std::size_t frames = right["summary"]["frames"].get<std::size_t>();
  const std::size_t fitted = right["summary"]["fitted"].get<std::size_t>();
  EXPECT_EQ(frames, right["frames"].size());
  EXPECT_GT(fitted, frames / 2);
  // Segments cover the fitted frames, in order, without overlap.
  ASSERT_TRUE(right["segments"].is_array());
  ASSERT_FALSE(right["segments"].empty());
  std::size_t covered = 0, next = 0;
  for (const nlohmann::json& s : right["segments"]) {
    EXPECT_GE(s["first"].get<std::size_t>(), next);
    next = s["last"].get<std::size_t>() + 1;
    covered += s["frames"].get<std::size_t>();
  }
  EXPECT_EQ(covered, fitted);  // every fitted frame has a nearest shape
  // The pixel-to-millimetre scale used is reported.
  EXPECT_GT(right["image_scale"]["mm_per_px"].get<double>(), 0.0);
  // The body's elbow and shoulders give every fitted frame its wrist angles
  // (docs/fitting.md, "Orientation from the arm": 3 of 145 clamped).
  ASSERT_TRUE(right["summary"].contains("arm"));
  EXPECT_EQ(right["summary"]["arm"]["frames"].get<std::size_t>(), fitted);
  EXPECT_LT(right["summary"]["arm"]["clamped"].get<std::size_t>(), fitted / 10);
  for (const nlohmann::json& f : right["frames"])
    if (f.contains("handshape")) {
      ASSERT_TRUE(f.contains("arm"));
      EXPECT_EQ(f["arm"]["signer_frame"], "shoulders");
    }

  // --hand left asks for the hand that is never seen: an error, nothing written.
  const auto left = runCommand(kCli + " fit " + shellQuote(pose) + " --hand left -o " +
                               shellQuote(path("left.json")));
  EXPECT_EQ(left.exit_code, 1);
  EXPECT_NE(left.err.find("no hand with a detected frame"), std::string::npos) << left.err;
  EXPECT_FALSE(std::filesystem::exists(path("left.json")));

  // A cut file: the error names the offset; nothing is written.
  Result<std::string> bytes = readTextFile(pose, std::size_t{16} << 20);
  ASSERT_TRUE(bytes.ok());
  ASSERT_TRUE(writeFileAtomic(path("cut.pose"), bytes.value().substr(0, 1000)).ok());
  const auto cut = runCommand(kCli + " fit " + shellQuote(path("cut.pose")) + " -o " +
                              shellQuote(path("cut.json")));
  EXPECT_EQ(cut.exit_code, 1);
  EXPECT_NE(cut.err.find("offset "), std::string::npos) << cut.err;
  EXPECT_FALSE(std::filesystem::exists(path("cut.json")));
}

// MediaPipe Holistic JSON (tests/data/holistic/mediapipe_holistic.json: 12
// frames of the shared recording, right hand only; tests/data/README.md) is
// detected by its members and fitted like a .pose file. Its mirror image,
// with the right hand moved to leftHandLandmarks and the body's sides
// swapped, is a left-handed signer: both hands are fitted, each as its side,
// to the same handshapes.
const std::string kHolistic = kSource + "/tests/data/holistic/mediapipe_holistic.json";
// A mirrored hand fitted as the other side: the same controls up to the
// solver's convergence (measured: at most 1.7e-4 degrees, the wrist's
// flexion equal).
constexpr double kMirrorControlToleranceDeg = 0.01;

TEST_F(FitCli, HolisticJsonIsDetectedAndFitsBothHandsWithTheirSides) {
  const auto fit = runCommand(kCli + " fit " + shellQuote(kHolistic) + " --compact -o " +
                              shellQuote(path("holistic.json")));
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  EXPECT_EQ(fit.err.find("Warning"), std::string::npos) << fit.err;  // it gives the image size
  const nlohmann::json out = readJson("holistic.json");
  ASSERT_TRUE(out.is_object());
  EXPECT_EQ(out["format"], "handshape-fit/1");
  EXPECT_EQ(out["fps"], 24.0);
  ASSERT_EQ(out["hands"].size(), 1u);
  EXPECT_EQ(out["absent_hands"], nlohmann::json::array({"left"}));
  const nlohmann::json& right = out["hands"][0];
  EXPECT_EQ(right["hand"], "right");
  EXPECT_EQ(right["hand_from"], "file");
  EXPECT_EQ(right["component"], "rightHandLandmarks");
  EXPECT_EQ(right["summary"]["frames"], 12);
  EXPECT_EQ(right["summary"]["fitted"], 9);         // frames 3-11 show the hand
  EXPECT_EQ(right["summary"]["arm"]["frames"], 9);  // the wrist angles of every fitted frame

  // Standard input is detected the same way.
  Result<std::string> text = readTextFile(kHolistic);
  ASSERT_TRUE(text.ok()) << text.error();
  const auto piped = runCommand(kCli + " fit - --compact", text.value());
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_NE(piped.out.find("\"component\":\"rightHandLandmarks\""), std::string::npos);

  // The mirror image: x -> 1 - x, the hand and the body's sides swapped.
  nlohmann::json both = nlohmann::json::parse(text.value());
  for (nlohmann::json& frame : both["frames"]) {
    for (const char* key : {"poseLandmarks", "rightHandLandmarks"})
      if (frame.contains(key))
        for (nlohmann::json& p : frame[key])
          if (p.is_object()) p["x"] = 1.0 - p["x"].get<double>();
    if (frame.contains("poseLandmarks"))
      for (std::size_t i = 11; i <= 15; i += 2)
        std::swap(frame["poseLandmarks"][i], frame["poseLandmarks"][i + 1]);
    if (frame.contains("rightHandLandmarks")) {
      frame["leftHandLandmarks"] = frame["rightHandLandmarks"];
      frame.erase("rightHandLandmarks");
    }
  }
  // Both hands: the mirror's left hand beside the original's right one.
  nlohmann::json original = nlohmann::json::parse(text.value());
  for (std::size_t f = 0; f < both["frames"].size(); ++f)
    if (original["frames"][f].contains("rightHandLandmarks"))
      both["frames"][f]["rightHandLandmarks"] = original["frames"][f]["rightHandLandmarks"];
  // The right arm's points are the original's, the left's the mirror's:
  // each hand keeps its own arm (the mirrored pose's left side).
  for (std::size_t f = 0; f < both["frames"].size(); ++f)
    if (original["frames"][f].contains("poseLandmarks"))
      for (std::size_t i : {std::size_t{12}, std::size_t{14}, std::size_t{16}})
        both["frames"][f]["poseLandmarks"][i] = original["frames"][f]["poseLandmarks"][i];
  ASSERT_TRUE(writeFileAtomic(path("both.json"), both.dump()).ok());
  const auto two = runCommand(kCli + " fit " + shellQuote(path("both.json")) + " --compact -o " +
                              shellQuote(path("both_fit.json")));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const nlohmann::json hands = readJson("both_fit.json");
  ASSERT_EQ(hands["hands"].size(), 2u);
  EXPECT_EQ(hands["absent_hands"], nlohmann::json::array());
  const nlohmann::json& l = hands["hands"][0];
  const nlohmann::json& r = hands["hands"][1];
  EXPECT_EQ(l["hand"], "left");
  EXPECT_EQ(l["component"], "leftHandLandmarks");
  EXPECT_EQ(r["hand"], "right");
  ASSERT_EQ(l["frames"].size(), r["frames"].size());
  int compared = 0;
  for (std::size_t f = 0; f < l["frames"].size(); ++f) {
    const nlohmann::json& a = l["frames"][f];
    const nlohmann::json& b = r["frames"][f];
    ASSERT_EQ(a.contains("handshape"), b.contains("handshape")) << "frame " << f;
    if (!a.contains("handshape")) continue;
    ++compared;
    EXPECT_EQ(a["handshape"]["hand"], "left");
    for (const char* digit : {"thumb", "index", "middle", "ring", "pinky"})
      for (const auto& [key, value] : b["handshape"][digit].items())
        EXPECT_NEAR(a["handshape"][digit][key].get<double>(), value.get<double>(),
                    kMirrorControlToleranceDeg)
            << "frame " << f << ", " << digit << "." << key;
    EXPECT_EQ(a["nearest"][0]["name"], b["nearest"][0]["name"]) << "frame " << f;
    ASSERT_TRUE(a.contains("arm")) << "frame " << f;  // the left arm's wrist angles
    EXPECT_NEAR(a["arm"]["wrist_unclamped"]["flexion"].get<double>(),
                b["arm"]["wrist_unclamped"]["flexion"].get<double>(), kMirrorControlToleranceDeg);
  }
  EXPECT_EQ(compared, 9);
}

TEST_F(FitCli, BadHolisticJsonIsRefusedWithNothingWritten) {
  Result<std::string> text = readTextFile(kHolistic);
  ASSERT_TRUE(text.ok()) << text.error();
  nlohmann::json value = nlohmann::json::parse(text.value());
  value["frames"][4]["rightHandLandmarks"].erase(20);
  ASSERT_TRUE(writeFileAtomic(path("short.json"), value.dump()).ok());
  const auto shortened = runCommand(kCli + " fit " + shellQuote(path("short.json")) + " -o " +
                                    shellQuote(path("short_fit.json")));
  EXPECT_EQ(shortened.exit_code, 1);
  EXPECT_NE(shortened.err.find("short.json: frame 4, rightHandLandmarks: expected 21 landmarks, "
                               "got 20"),
            std::string::npos)
      << shortened.err;
  EXPECT_FALSE(std::filesystem::exists(path("short_fit.json")));

  // Cut in the middle: not JSON, so reported by the JSON parser with the byte.
  ASSERT_TRUE(writeFileAtomic(path("cut.json"), text.value().substr(0, 5000)).ok());
  const auto cut = runCommand(kCli + " fit " + shellQuote(path("cut.json")) + " -o " +
                              shellQuote(path("cut_fit.json")));
  EXPECT_EQ(cut.exit_code, 1);
  EXPECT_NE(cut.err.find("byte"), std::string::npos) << cut.err;
  EXPECT_FALSE(std::filesystem::exists(path("cut_fit.json")));

  // Without the image size: fitted, with a warning that x and y are taken as
  // one unit.
  value = nlohmann::json::parse(text.value());
  value.erase("width");
  value.erase("height");
  ASSERT_TRUE(writeFileAtomic(path("nosize.json"), value.dump()).ok());
  const auto nosize = runCommand(kCli + " fit " + shellQuote(path("nosize.json")) + " -o " +
                                 shellQuote(path("nosize_fit.json")));
  EXPECT_EQ(nosize.exit_code, 0) << nosize.err;
  EXPECT_NE(nosize.err.find("Warning: " + path("nosize.json") + " gives no image width and height"),
            std::string::npos)
      << nosize.err;
}

}  // namespace
}  // namespace handshape
