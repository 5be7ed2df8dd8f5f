#include "handshape/animation/letter_movements.h"

#include "handshape/formats/gltf.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/handshape_library.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace handshape {
namespace {

using ::testing::HasSubstr;

const HandModel& model() { return HandModel::standard(); }

Handshape libraryShape(const char* id) {
  Result<const LibraryEntry*> e = HandshapeLibrary::builtin().resolve(id);
  EXPECT_TRUE(e.ok()) << id;
  return e.ok() ? e.value()->handshape : Handshape{};
}

// A landmark's path in the signer's space (mm), sampled every `dt` seconds,
// as the exporters place it: signerFromPalm · p + position.
std::vector<Vec3> tipPath(const HandshapeSequence& seq, Landmark tip, double dt = 0.005) {
  std::vector<Vec3> path;
  for (double t = 0; t <= seq.duration() + 1e-9; t += dt) {
    HandPose pose;
    poseFromControls(model(), sampleControls(model(), seq, t), pose, nullptr, {.side = seq.side});
    path.push_back(sampleOrientation(seq, t).signerFromPalm() * pose.landmarks[index(tip)] +
                   samplePosition(seq, t));
  }
  return path;
}

// Sign changes of x's steps, ignoring steps under `still` mm (a stop).
int xReversals(const std::vector<Vec3>& path, double still = 1e-6) {
  int reversals = 0, last = 0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double dx = path[i].x() - path[i - 1].x();
    if (std::abs(dx) < still) continue;
    const int sign = dx > 0 ? 1 : -1;
    if (last != 0 && sign != last) ++reversals;
    last = sign;
  }
  return reversals;
}

TEST(LetterMovements, OnlyJAndZMove) {
  EXPECT_TRUE(hasLetterMovement("j"));
  EXPECT_TRUE(hasLetterMovement("z"));
  EXPECT_FALSE(hasLetterMovement("i"));
  Result<HandshapeSequence> a = letterMovement("a", Handshape{});
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.error(), HasSubstr("'a' has no movement"));
}

// Z: three strokes, so x reverses twice (signer's left → right, back to the
// left while going down, right again); 150 mm wide, top above bottom.
TEST(LetterMovements, ZIndexTipTracesThreeStrokes) {
  Result<HandshapeSequence> z = letterMovement("z", libraryShape("z"));
  ASSERT_TRUE(z.ok()) << z.error();
  EXPECT_GE(z.value().duration(), 0.6);
  EXPECT_LE(z.value().duration(), 0.8);
  const std::vector<Vec3> path = tipPath(z.value(), Landmark::IndexTip);
  EXPECT_EQ(xReversals(path), 2);
  double lo = 1e9, hi = -1e9;
  for (const Vec3& p : path) {
    lo = std::min(lo, p.x());
    hi = std::max(hi, p.x());
  }
  EXPECT_NEAR(hi - lo, 150.0, 1.0);
  // It starts on the signer's left (+X) at the top and ends on the right
  // (-X) at the bottom: the signer's Z.
  EXPECT_GT(path.front().x(), path.back().x() + 100);
  EXPECT_GT(path.front().y(), path.back().y() + 100);
  // The handshape holds: every key is 1's controls.
  for (const SequenceKey& k : z.value().keys)
    EXPECT_EQ(k.handshape.controls, libraryShape("z").controls);
}

// J: the pinky tip goes down, and from its lowest point it curves toward
// the signer's midline (+X for a right hand, the thumb's side) and toward
// the body (-Z), by the forearm's supination.
TEST(LetterMovements, JPinkyTipCurvesTowardTheMidlineAndTheBody) {
  Result<HandshapeSequence> j = letterMovement("j", libraryShape("j"));
  ASSERT_TRUE(j.ok()) << j.error();
  const std::vector<Vec3> path = tipPath(j.value(), Landmark::PinkyTip);
  std::size_t lowest = 0;
  for (std::size_t i = 1; i < path.size(); ++i)
    if (path[i].y() < path[lowest].y()) lowest = i;
  EXPECT_GT(path.front().y() - path[lowest].y(), 50.0) << "the stroke down";
  EXPECT_LT(lowest + 1, path.size()) << "the lowest point is not the end: the hook comes up";
  const Vec3 hook = path.back() - path[lowest];
  EXPECT_GT(hook.x(), 15.0) << "toward the midline";
  EXPECT_LT(hook.z(), -15.0) << "toward the body";
  EXPECT_GT(hook.y(), 0.0) << "and up";
  // Going down first: the first part of the path is nearly vertical.
  const Vec3 down = path[path.size() / 4] - path.front();
  EXPECT_GT(-down.y(), 3 * std::hypot(down.x(), down.z()));
  // The forearm supinates 90° in all.
  EXPECT_NEAR(j.value().keys.front().handshape.orientation->wrist.forearm_rotation -
                  j.value().keys.back().handshape.orientation->wrist.forearm_rotation,
              90.0, 1e-9);
}

// The forearm holds still while the wrist turns the hand: its frame,
// signerFromPalm · forearmFromPalm(wrist)ᵀ, is the same at every key.
TEST(LetterMovements, JTurnsTheHandByTheForearmNotTheArm) {
  Result<HandshapeSequence> j = letterMovement("j", libraryShape("j"));
  ASSERT_TRUE(j.ok());
  const auto forearm = [](const SequenceKey& k) {
    const HandOrientation& o = *k.handshape.orientation;
    return Mat3(o.signerFromPalm() * forearmFromPalm(o.wrist).transpose());
  };
  for (const SequenceKey& k : j.value().keys)
    EXPECT_LT((forearm(k) - forearm(j.value().keys.front())).norm(), 1e-9) << k.time;
}

TEST(LetterMovements, ALeftHandMirrorsTheMovement) {
  const Handshape i = libraryShape("j");
  Result<HandshapeSequence> right = letterMovement("j", i);
  Result<HandshapeSequence> left = letterMovement("j", i, Side::Left);
  ASSERT_TRUE(right.ok() && left.ok());
  EXPECT_EQ(left.value().side, Side::Left);
  const std::vector<Vec3> r = tipPath(right.value(), Landmark::PinkyTip);
  const std::vector<Vec3> l = tipPath(left.value(), Landmark::PinkyTip);
  ASSERT_EQ(r.size(), l.size());
  for (std::size_t k = 0; k < r.size(); ++k)
    EXPECT_LT((l[k] - Vec3(-r[k].x(), r[k].y(), r[k].z())).norm(), 1e-9) << k;
}

// The exported GLB animates the forearm's translation along the trajectory.
TEST(LetterMovements, TheGlbAnimatesTheRootTranslation) {
  Result<HandshapeSequence> z = letterMovement("z", libraryShape("z"));
  ASSERT_TRUE(z.ok());
  Result<GltfFile> file = gltfFromSequence(model(), z.value(), nullptr, {.binary = false});
  ASSERT_TRUE(file.ok()) << file.error();
  const nlohmann::json g = nlohmann::json::parse(file.value().bytes);
  bool translation = false;
  for (const auto& c : g["animations"][0]["channels"])
    if (c["target"]["path"] == "translation" &&
        g["nodes"][c["target"]["node"].get<std::size_t>()]["name"] == "forearm")
      translation = true;
  EXPECT_TRUE(translation);
}

}  // namespace
}  // namespace handshape
