// The JSON printed by `handshape pose` and `handshape model`.
#include "handshape/formats/pose_json.h"

#include <gtest/gtest.h>

namespace handshape {
namespace {

TEST(PoseJson, HoldsLandmarksJointsBodiesAndClamps) {
  const HandModel& model = HandModel::standard();
  HandshapeControls c;
  c.finger(Finger::Index).hook = 60;
  c.finger(Finger::Ring).bend = 400;  // clamped to 210
  ClampReport report;
  const JointAngles a = jointAngles(model, c, &report);
  HandPose pose;
  forwardKinematics(model, a, pose);
  const nlohmann::json j = poseJson(a, pose, report, Side::Right);

  ASSERT_EQ(j["landmarks"].size(), 21u);
  EXPECT_EQ(j["landmark_names"][8], "index_tip");
  for (std::size_t l = 0; l < kLandmarkCount; ++l)
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_EQ(j["landmarks"][l][k].get<double>(), pose.landmarks[l][static_cast<Eigen::Index>(k)]);

  EXPECT_NEAR(j["joints"]["index.pip"].get<double>(), 60.0, 1e-9);
  EXPECT_NEAR(j["joints"]["index.dip"].get<double>(), 40.0, 1e-9);
  EXPECT_NEAR(j["joints"]["ring.mcp.bend"].get<double>(), 90.0, 1e-9);
  for (const char* key : {"index.mcp.spread", "index.mcp.twist", "index.mcp.bend", "thumb.cmc.bend",
                          "thumb.cmc.spread", "thumb.cmc.twist", "thumb.mcp", "thumb.ip"})
    EXPECT_TRUE(j["joints"].contains(key)) << key;
  EXPECT_EQ(j["joints"].size(), 4u * 5u + 5u);

  ASSERT_EQ(j["bodies"].size(), 16u);
  EXPECT_EQ(j["bodies"][0]["name"], "palm");
  EXPECT_TRUE(j["bodies"][0]["parent"].is_null());
  EXPECT_EQ(j["bodies"][5]["parent"], "index_proximal");
  // The quaternion [w, x, y, z] is the rotation matrix's.
  for (std::size_t b = 0; b < 16; ++b) {
    const auto& q = j["bodies"][b]["quaternion_wxyz"];
    const Quat quat(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(), q[3].get<double>());
    EXPECT_NEAR(quat.norm(), 1.0, 1e-12);
    EXPECT_TRUE(quat.toRotationMatrix().isApprox(pose.bodies[b].rotation, 1e-12)) << b;
    EXPECT_GE(q[0].get<double>(), 0.0);
  }

  ASSERT_EQ(j["clamped"].size(), 1u);
  EXPECT_EQ(j["clamped"][0]["control"], "ring.bend");
  EXPECT_EQ(j["clamped"][0]["asked"], 400.0);
  EXPECT_EQ(j["clamped"][0]["used"], 210.0);
}

TEST(ModelJson, HoldsGeometryTwistsAndLimits) {
  const HandModel& model = HandModel::standard();
  const nlohmann::json j = modelJson(model);
  EXPECT_EQ(j["hand_length"], 190.0);
  EXPECT_NEAR(j["fingers"]["index"]["convergence_twist"].get<double>(),
              toDegrees(model.finger(Finger::Index).convergence_twist), 1e-12);
  EXPECT_EQ(j["fingers"]["middle"]["convergence_twist"], 0.0);
  EXPECT_EQ(j["limits"]["finger.pip"][1], 120.0);
  EXPECT_EQ(j["control_ranges"]["index.bend"][1], 210.0);
  EXPECT_EQ(j["control_ranges"].size(), 16u);
  EXPECT_EQ(j["bodies"].size(), 16u);
}

}  // namespace
}  // namespace handshape
