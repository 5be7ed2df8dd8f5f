// The handshape-fit/1 writer (fitting/fit_json.h; docs/file_formats.md,
// "handshape-fit/1"; docs/cli.md, "handshape fit") on small synthetic fits:
// the document's settings, a frame's report, root and nearest candidates at
// their written precisions, the optional arm fields and the arm summary, a
// frame without a fit, the segments, and a .pose file's wrapper. The texts
// expected are what `handshape fit` wrote before the writer left the CLI.

#include "handshape/fitting/fit_json.h"

#include <gtest/gtest.h>

#include "support/contract_violation.h"
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace handshape {
namespace {

const HandModel& model() { return HandModel::standard(); }

// A converged fit with numbers that show each rounding: mm to 0.001, the
// quaternion to 1e-6; one landmark missing.
HandFit convergedFit() {
  HandFit fit;
  fit.report.termination = FitTermination::Converged;
  fit.report.message = "ok";
  fit.report.iterations = 7;
  fit.report.start = FitStart::Warm;
  fit.report.initial_cost = 812.34567;
  fit.report.final_cost = 41.2;
  for (std::size_t i = 0; i < kLandmarkCount; ++i)
    fit.report.residual_mm[i] = 1.0 + 0.5 * static_cast<double>(i);
  fit.report.residual_mm[3] = std::nullopt;
  fit.report.residual_mm[0] = 1.23456;
  fit.root.translation = Vec3(1.23456, -2.5, 650.0004);
  fit.scale = 1.1;
  return fit;
}

HandFit failedFit() {
  HandFit fit;
  fit.report.termination = FitTermination::InsufficientLandmarks;
  fit.report.message = "3 landmarks present, 6 needed";
  return fit;
}

HandshapeMatch match(const std::string& name, double distance_mm,
                     std::optional<double> orientation_deg = std::nullopt) {
  HandshapeMatch m;
  m.name = name;
  m.distance_mm = distance_mm;
  m.orientation_deg = orientation_deg;
  return m;
}

// An arm reading with the forearm's rotation unknown and no elbow bend (no
// shoulder): both written as null.
ArmFit armWithoutShoulder() {
  ArmFit arm;
  arm.wrist.flexion = 15.00049;
  arm.wrist.deviation = -10.0;
  arm.unclamped.flexion = 95.1234;
  arm.unclamped.deviation = -10.0;
  arm.clamped = true;
  arm.forearm_rotation_known = false;
  arm.orientation.fingers = Vec3(0.12344, 0.98765432, 0.0);
  arm.orientation.palm = Vec3(0.0, 0.0, 1.0);
  arm.signer_frame = SignerFrameSource::Camera;
  return arm;
}

FitRecord record(std::vector<HandFit> fits, std::vector<std::vector<HandshapeMatch>> nearest) {
  FitRecord r;
  r.input = "in.json";
  r.units = LandmarkUnits::WorldMetres;
  r.side = Side::Right;
  r.side_from = FitSideSource::Inferred;
  r.residual = FitResidual::BoneDirections;
  r.palm_offsets_from = PalmOffsetSource::Tracker;
  r.palm_offsets_per_hl[1] = Vec3(0.123456, -0.000004, 0.5);
  r.fits = std::move(fits);
  r.nearest = std::move(nearest);
  return r;
}

TEST(FitJson, WritesTheSettingsOfTheFit) {
  FitRecord r = record({convergedFit()}, {{}});
  const nlohmann::json out = fitJson(r, model());
  EXPECT_EQ(out["format"], "handshape-fit/1");
  EXPECT_EQ(out["input"], "in.json");
  EXPECT_EQ(out["units"], "world_m");
  EXPECT_EQ(out["hand"], "right");
  EXPECT_EQ(out["hand_from"], "inferred");
  EXPECT_FALSE(out.contains("file_handedness"));
  EXPECT_EQ(out["residual"], "bone_directions");
  EXPECT_EQ(out["hand_model_length_mm"].get<double>(), model().handLength());  // unrounded
  EXPECT_EQ(out["palm_offsets"].dump(),
            R"({"from":"tracker","per_hand_length":[[0.0,0.0,0.0],[0.12346,-0.0,0.5],)"
            R"([0.0,0.0,0.0],[0.0,0.0,0.0],[0.0,0.0,0.0],[0.0,0.0,0.0]]})");
  EXPECT_FALSE(out.contains("component"));
  EXPECT_FALSE(out.contains("image_scale"));

  r.side = Side::Left;
  r.side_from = FitSideSource::Flag;
  r.file_handedness = Side::Right;
  r.residual = FitResidual::Positions;
  r.palm_offsets_from = PalmOffsetSource::Calibrated;
  r.units = LandmarkUnits::ModelMillimetres;
  const nlohmann::json left = fitJson(r, model());
  EXPECT_EQ(left["hand"], "left");
  EXPECT_EQ(left["hand_from"], "flag");
  EXPECT_EQ(left["file_handedness"], "right");
  EXPECT_EQ(left["residual"], "positions");
  EXPECT_EQ(left["palm_offsets"]["from"], "calibrated");
  EXPECT_EQ(left["units"], "model_mm");
  EXPECT_EQ(name(FitSideSource::File), "file");
  EXPECT_EQ(name(PalmOffsetSource::None), "none");
}

TEST(FitJson, WritesAFramesReportRootAndNearestAtTheirPrecisions) {
  const nlohmann::json out = fitJson(
      record({convergedFit()}, {{match("D", 1.23449), match("U", 4.5, 12.34567)}}), model());
  ASSERT_EQ(out["frames"].size(), 1u);
  const nlohmann::json& f = out["frames"][0];
  EXPECT_EQ(f["frame"], 0);
  EXPECT_EQ(f["report"].dump(),
            R"({"final_cost":41.2,"initial_cost":812.346,"iterations":7,"message":"ok",)"
            R"("residual_median_mm":6.25,"residual_mm":[1.235,1.5,2.0,null,3.0,3.5,4.0,4.5,)"
            R"(5.0,5.5,6.0,6.5,7.0,7.5,8.0,8.5,9.0,9.5,10.0,10.5,11.0],)"
            R"("residual_p95_mm":10.525,"start":"warm","termination":"converged"})");
  EXPECT_EQ(f["root"].dump(),
            R"({"rotation_wxyz":[1.0,0.0,0.0,0.0],"translation_mm":[1.235,-2.5,650.0]})");
  EXPECT_EQ(f["hand_length_mm"].get<double>(),
            std::round(1.1 * model().handLength() * 1000.0) / 1000.0);
  EXPECT_EQ(f["handshape"]["hand"], "right");
  EXPECT_EQ(f["nearest"].dump(), R"([{"distance_mm":1.234,"name":"D"},)"
                                 R"({"distance_mm":4.5,"name":"U","orientation_deg":12.346}])");
  EXPECT_FALSE(f.contains("arm"));
  EXPECT_FALSE(out["summary"].contains("arm"));
}

TEST(FitJson, WritesTheArmFieldsOnlyWhenAFrameHasThem) {
  HandFit with_arm = convergedFit();
  with_arm.arm = armWithoutShoulder();
  const nlohmann::json out = fitJson(record({with_arm, convergedFit()}, {{}, {}}), model());
  const nlohmann::json& f = out["frames"][0];
  ASSERT_TRUE(f.contains("arm"));
  EXPECT_EQ(f["arm"].dump(),
            R"({"clamped":true,"elbow_bend_deg":null,"forearm_rotation_known":false,)"
            R"("orientation":{"fingers":[0.1234,0.9877,0.0],"fingers_name":"up",)"
            R"("palm":[0.0,0.0,1.0],"palm_name":"forward"},"signer_frame":"camera",)"
            R"("wrist":{"deviation":-10.0,"flexion":15.0,"forearm_rotation":null},)"
            R"("wrist_unclamped":{"deviation":-10.0,"flexion":95.123,"forearm_rotation":null}})");
  EXPECT_FALSE(out["frames"][1].contains("arm"));
  // The summary's arm block counts the frames with an arm and takes medians
  // of the unclamped angles; no frame knows the forearm's rotation.
  EXPECT_EQ(out["summary"]["arm"].dump(),
            R"({"clamped":1,"forearm_rotation_known":0,"frames":1,"median_deviation":-10.0,)"
            R"("median_flexion":95.123,"median_forearm_rotation":null})");

  // Known rotation and elbow bend: numbers instead of null.
  with_arm.arm->forearm_rotation_known = true;
  with_arm.arm->wrist.forearm_rotation = 30.0004;
  with_arm.arm->unclamped.forearm_rotation = 30.0004;
  with_arm.arm->elbow_bend_deg = 88.88888;
  with_arm.arm->signer_frame = SignerFrameSource::Shoulders;
  const nlohmann::json known = fitJson(record({with_arm}, {{}}), model());
  const nlohmann::json& arm = known["frames"][0]["arm"];
  EXPECT_EQ(arm["wrist"]["forearm_rotation"].get<double>(), 30.0);
  EXPECT_EQ(arm["elbow_bend_deg"].get<double>(), 88.889);
  EXPECT_EQ(arm["signer_frame"], "shoulders");
  EXPECT_EQ(known["summary"]["arm"]["forearm_rotation_known"], 1);
  EXPECT_EQ(known["summary"]["arm"]["median_forearm_rotation"].get<double>(), 30.0);
}

TEST(FitJson, AFrameWithoutAFitHasOnlyItsReportAndEndsASegment) {
  const nlohmann::json out = fitJson(
      record(
          {convergedFit(), convergedFit(), failedFit(), convergedFit()},
          {{match("A", 1.0)}, {match("A", 2.0)}, {match("never written", 0.0)}, {match("B", 3.0)}}),
      model());
  const nlohmann::json& failed = out["frames"][2];
  EXPECT_EQ(failed.size(), 2u) << failed.dump();  // "frame" and "report"
  EXPECT_EQ(failed["frame"], 2);
  EXPECT_EQ(failed["report"]["termination"], "insufficient_landmarks");
  EXPECT_EQ(failed["report"]["residual_median_mm"].get<double>(), 0.0);
  EXPECT_EQ(out["segments"].dump(),
            R"([{"first":0,"frames":2,"last":1,"median_distance_mm":1.5,"name":"A"},)"
            R"({"first":3,"frames":1,"last":3,"median_distance_mm":3.0,"name":"B"}])");
  EXPECT_EQ(out["summary"].dump(),
            R"({"fitted":3,"frames":4,"median_of_frame_median_residual_mm":6.25,)"
            R"("median_of_frame_p95_residual_mm":10.525,"p95_of_frame_p95_residual_mm":10.525})");
}

TEST(FitJson, SummarizeFitsGivesTheUnroundedFigures) {
  HandFit a = convergedFit();
  HandFit b = convergedFit();
  for (auto& r : b.report.residual_mm)
    if (r) *r *= 2.0;
  const FitSummary s = summarizeFits(std::vector<HandFit>{a, failedFit(), b});
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.fitted, 2u);
  EXPECT_DOUBLE_EQ(s.median_of_frame_median_residual_mm,
                   0.5 * (a.report.medianResidualMm() + b.report.medianResidualMm()));
  EXPECT_EQ(s.arm_frames, 0u);
  EXPECT_FALSE(s.median_flexion.has_value());
  const FitSummary none = summarizeFits(std::vector<HandFit>{});
  EXPECT_EQ(none.fitted, 0u);
  EXPECT_EQ(none.median_of_frame_p95_residual_mm, 0.0);
}

TEST(FitJson, APoseFilesHandsCarryTheirImageScale) {
  FitRecord right = record({convergedFit()}, {{}});
  right.side_from = FitSideSource::File;
  FitImageScale image;
  image.component = "RIGHT_HAND_LANDMARKS";
  image.scale.mm_per_unit = 0.123456789;
  image.scale.median_palm_units = 512.34567;
  image.scale.frames_used = 145;
  image.palm_mm = 90.00049;
  right.image = image;
  const std::vector<FitRecord> hands{right};
  const std::vector<Side> absent{Side::Left};
  const nlohmann::json out = fitPoseJson("clip.pose", 25.0, hands, absent, model());
  EXPECT_EQ(out["format"], "handshape-fit/1");
  EXPECT_EQ(out["input"], "clip.pose");
  EXPECT_EQ(out["fps"].get<double>(), 25.0);
  EXPECT_EQ(out["absent_hands"].dump(), R"(["left"])");
  ASSERT_EQ(out["hands"].size(), 1u);
  const nlohmann::json& hand = out["hands"][0];
  EXPECT_EQ(hand["units"], "image_px");  // the file's units, not the scaled ones fitted
  EXPECT_EQ(hand["hand_from"], "file");
  EXPECT_EQ(hand["component"], "RIGHT_HAND_LANDMARKS");
  EXPECT_EQ(hand["image_scale"].dump(),
            R"({"frames_used":145,"median_palm_px":512.346,"mm_per_px":0.123457,)"
            R"("palm_mm":90.0})");
}

TEST(FitJson, OneListOfCandidatesPerFitIsAContract) {
  EXPECT_THROW((void)fitJson(record({convergedFit(), convergedFit()}, {{}}), model()),
               testing::ContractViolation);
}

}  // namespace
}  // namespace handshape
