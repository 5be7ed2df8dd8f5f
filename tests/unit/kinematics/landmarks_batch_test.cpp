// landmarksBatch, the single-precision batched path: it must give the double
// path's landmarks within float accuracy, clamp exactly as jointAngles does,
// and not depend on where a pose falls in its block of poses.

#include "handshape/controls/controls.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/hand_model.h"

#include <gtest/gtest.h>

#include "support/contract_violation.h"
#include "support/random_controls.h"
#include "support/tolerances.h"
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace handshape {
namespace {

using testing::kBatchFloatMm;

constexpr std::size_t kFloatsPerPose = 3 * kLandmarkCount;

std::vector<float> batch(const HandModel& model, const std::vector<HandshapeControls>& poses) {
  std::vector<float> out(kFloatsPerPose * poses.size());
  landmarksBatch(model, poses, out);
  return out;
}

// Random poses, a third within the limits and the rest up to 30% of each
// range beyond them, plus the corners of the control ranges.
std::vector<HandshapeControls> testPoses(const HandModel& model, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<HandshapeControls> poses;
  for (int i = 0; i < count; ++i)
    poses.push_back(testing::randomControls(rng, model.limits(), i % 3 ? 0.3 : 0.0));
  for (int pattern = 0; pattern < 4; ++pattern) {
    HandshapeControls c;
    for (int i = 0; i < kControlCount; ++i) {
      const RangeDeg r = controlRange(model.limits(), static_cast<Control>(i));
      const bool high = pattern == 1 || (pattern == 2 && i % 2 == 0) || (pattern == 3 && i % 2);
      set(c, static_cast<Control>(i), high ? r.max : r.min);
    }
    poses.push_back(c);
  }
  return poses;
}

const HandModel& smallHand() {
  static const HandModel model = [] {
    HandModelSettings s;
    s.hand_length_mm = 165.0;
    s.hand_breadth_mm = 76.0;
    s.limits.finger_pip = {0.0, 110.0};
    s.limits.thumb_cmc_twist = {5.0, 40.0};
    Result<HandModel> r = HandModel::create(s);
    HANDSHAPE_ASSERT(r.ok(), "the small test hand must build");
    return std::move(r).value();
  }();
  return model;
}

class LandmarksBatch : public ::testing::TestWithParam<const HandModel*> {};

TEST_P(LandmarksBatch, MatchesTheDoublePathWithinFloatAccuracy) {
  const HandModel& model = *GetParam();
  const std::vector<HandshapeControls> poses = testPoses(model, 5000, 11);
  const std::vector<float> out = batch(model, poses);
  HandPose pose;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    poseFromControls(model, poses[i], pose);
    for (std::size_t l = 0; l < kLandmarkCount; ++l)
      for (int a = 0; a < 3; ++a) {
        const double error = std::abs(
            static_cast<double>(out[kFloatsPerPose * i + 3 * l + static_cast<std::size_t>(a)]) -
            pose.landmarks[l][a]);
        ASSERT_LE(error, kBatchFloatMm)
            << "pose " << i << ", " << kLandmarkNames[l] << " axis " << a;
      }
  }
}

TEST_P(LandmarksBatch, ClampsExactlyAsJointAnglesDoes) {
  // Each pose beyond the limits gives the same floats as the pose with the
  // values jointAngles reports using.
  const HandModel& model = *GetParam();
  std::mt19937_64 rng(12);
  std::vector<HandshapeControls> asked, clamped;
  while (asked.size() < 500) {
    const HandshapeControls c = testing::randomControls(rng, model.limits(), 0.5);
    ClampReport report;
    (void)jointAngles(model, c, &report);
    if (report.empty()) continue;
    HandshapeControls used = c;
    for (const ClampedControl& item : report) set(used, item.control, item.used);
    asked.push_back(c);
    clamped.push_back(used);
  }
  EXPECT_EQ(batch(model, asked), batch(model, clamped));
}

TEST_P(LandmarksBatch, EveryPoseIsIndependentOfItsPlaceInTheBatch) {
  // Blocks of poses are transposed in and out: a pose must come out the same
  // alone, at the start, in the middle or in a partial last block.
  const HandModel& model = *GetParam();
  const std::vector<HandshapeControls> poses = testPoses(model, 45, 13);
  const std::vector<float> all = batch(model, poses);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::vector<float> alone = batch(model, {poses[i]});
    for (std::size_t k = 0; k < kFloatsPerPose; ++k)
      ASSERT_EQ(all[kFloatsPerPose * i + k], alone[k]) << "pose " << i << " float " << k;
  }
  for (std::size_t size : {0u, 1u, 3u, 4u, 5u, 15u, 16u, 17u, 31u, 33u}) {
    const std::vector<HandshapeControls> head(poses.begin(),
                                              poses.begin() + static_cast<std::ptrdiff_t>(size));
    const std::vector<float> out = batch(model, head);
    EXPECT_TRUE(std::equal(out.begin(), out.end(), all.begin())) << size << " poses";
  }
}

TEST_P(LandmarksBatch, TheWristIsTheOrigin) {
  const HandModel& model = *GetParam();
  const std::vector<float> out = batch(model, testPoses(model, 20, 14));
  for (std::size_t i = 0; i < out.size(); i += kFloatsPerPose)
    for (std::size_t a = 0; a < 3; ++a) EXPECT_EQ(out[i + a], 0.0f);
}

INSTANTIATE_TEST_SUITE_P(Hands, LandmarksBatch,
                         ::testing::Values(&HandModel::standard(), &smallHand()),
                         [](const ::testing::TestParamInfo<const HandModel*>& hand) {
                           return hand.index == 0 ? std::string("StandardHand")
                                                  : std::string("SmallHand");
                         });

TEST(LandmarksBatchContract, RejectsAWrongOutputSize) {
  std::vector<HandshapeControls> poses(3);
  std::vector<float> out(kFloatsPerPose * 3 - 1);
  EXPECT_THROW(landmarksBatch(HandModel::standard(), poses, out), testing::ContractViolation);
}

TEST(LandmarksBatchContract, RejectsNonFiniteControls) {
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
        -std::numeric_limits<double>::infinity()}) {
    std::vector<HandshapeControls> poses(21);
    poses[19].finger(Finger::Ring).hook = bad;
    std::vector<float> out(kFloatsPerPose * poses.size());
    EXPECT_THROW(landmarksBatch(HandModel::standard(), poses, out), testing::ContractViolation)
        << bad;
  }
}

}  // namespace
}  // namespace handshape
