#include "handshape/mesh/hand_mesh.h"

#include "handshape/mesh/mesh_checks.h"

#include <gtest/gtest.h>

#include "support/hand_meshes.h"
#include <cmath>
#include <numbers>

namespace handshape {
namespace {

using testing::standardHandMesh;

// Generalised winding number of a closed mesh around q (van Oosterom and
// Strackee's solid angle): 1 inside, 0 outside.
double windingNumber(const SkinnedMesh& m, const Vec3& q) {
  double total = 0;
  for (const auto& t : m.triangles) {
    const Vec3 a = m.positions[t[0]].cast<double>() - q;
    const Vec3 b = m.positions[t[1]].cast<double>() - q;
    const Vec3 c = m.positions[t[2]].cast<double>() - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    total += 2 * std::atan2(num, den);
  }
  return total / (4 * std::numbers::pi);
}

std::size_t nearestVertex(const SkinnedMesh& m, const Vec3& q) {
  std::size_t best = 0;
  double d = 1e30;
  for (std::size_t i = 0; i < m.vertexCount(); ++i) {
    const double e = (m.positions[i].cast<double>() - q).norm();
    if (e < d) {
      d = e;
      best = i;
    }
  }
  return best;
}

float weightOf(const SkinnedMesh& m, std::size_t v, Body b) {
  float w = 0;
  for (std::size_t k = 0; k < 4; ++k)
    if (m.joints[v][k] == static_cast<std::uint8_t>(index(b))) w += m.weights[v][k];
  return w;
}

TEST(HandMesh, IsAClosedOrientedSurfaceOfGenusZero) {
  const SkinnedMesh& m = standardHandMesh().skin;
  const MeshTopology t = meshTopology(m.vertexCount(), m.triangles);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.nonmanifold_edges, 0u);
  EXPECT_EQ(t.misoriented_edges, 0u);
  EXPECT_EQ(t.degenerate_triangles, 0u);
  EXPECT_EQ(t.unused_vertices, 0u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.euler_characteristic, 2);  // a sphere: no handles, no holes
  // Enough vertices to read knuckles and nails, few enough to render fast.
  EXPECT_GT(m.vertexCount(), 8000u);
  EXPECT_LT(m.vertexCount(), 60000u);
}

TEST(HandMesh, KeepsTheSkinnedMeshContract) {
  EXPECT_EQ(skinnedMeshContractViolation(standardHandMesh().skin), "");
  EXPECT_EQ(skinnedMeshContractViolation(standardHandMesh(Side::Left).skin), "");
}

TEST(HandMesh, TrianglesAndNormalsFaceOutward) {
  const SkinnedMesh& m = standardHandMesh().skin;
  EXPECT_GT(signedVolume(m.positions, m.triangles), 0.0);
  // Each triangle's winding agrees with its vertex normals (both outward).
  // The bind pose (the neutral handshape) lays the thumb into the index
  // finger's side, which folds the web between them: triangles weighted to
  // the thumb's metacarpal are checked apart, and again unfolded in a pose
  // with the thumb out (skinning_test.cpp).
  double area = 0, disagreeing = 0, web_area = 0, web_disagreeing = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector3f a = m.positions[t[0]], b = m.positions[t[1]], c = m.positions[t[2]];
    const Eigen::Vector3f n = (b - a).cross(c - a);
    const Eigen::Vector3f vn = m.normals[t[0]] + m.normals[t[1]] + m.normals[t[2]];
    bool web = false;
    for (std::uint32_t v : t) web = web || weightOf(m, v, Body::ThumbMetacarpal) > 0;
    const double da = static_cast<double>(n.norm());
    (web ? web_area : area) += da;
    if (n.dot(vn) <= 0) (web ? web_disagreeing : disagreeing) += da;
  }
  // Elsewhere the neutral pose presses the fingers together, which creases
  // the webs between them a little (a few triangles in ten thousand).
  EXPECT_LT(disagreeing / area, 1e-3);
  EXPECT_LT(web_disagreeing / web_area, 0.1);
}

TEST(HandMesh, JointsAreInsideAndTipsOnTheSurface) {
  const SkinnedMesh& m = standardHandMesh().skin;
  const HandPose bind = bindPose(HandModel::standard(), Side::Right);
  for (int l = 0; l < kLandmarkCount; ++l) {
    const Landmark lm = static_cast<Landmark>(l);
    const Vec3 p = bind.landmarks[index(lm)];
    const bool tip = lm == Landmark::ThumbTip || lm == Landmark::IndexTip ||
                     lm == Landmark::MiddleTip || lm == Landmark::RingTip ||
                     lm == Landmark::PinkyTip;
    if (tip) {
      // The skin crosses the digit's axis within 1.5 mm of the tip.
      const Vec3 axis = (p - bind.landmarks[index(lm) - 1]).normalized();
      EXPECT_GT(windingNumber(m, p - 1.5 * axis), 0.5) << kLandmarkNames[index(lm)];
      EXPECT_LT(windingNumber(m, p + 1.5 * axis), 0.5) << kLandmarkNames[index(lm)];
    } else {
      EXPECT_GT(windingNumber(m, p), 0.5) << kLandmarkNames[index(lm)] << " is outside the skin";
    }
  }
  // And a point well in front of the palm is outside.
  EXPECT_LT(std::abs(windingNumber(m, Vec3(60, 0, 60))), 0.01);
}

TEST(HandMesh, WeightsFollowTheBones) {
  const HandModel& model = HandModel::standard();
  const SkinnedMesh& m = standardHandMesh().skin;
  const HandPose bind = bindPose(model, Side::Right);
  // A fingertip moves with its distal phalanx alone.
  for (Finger f : kFingers) {
    const Vec3 tip = bind.landmarks[index(mcpLandmark(f)) + 3];
    const Body distal = static_cast<Body>(index(proximalBody(f)) + 2);
    EXPECT_FLOAT_EQ(weightOf(m, nearestVertex(m, tip), distal), 1.0f) << name(f);
  }
  // The middle of the palm's back moves with the palm alone.
  EXPECT_FLOAT_EQ(weightOf(m, nearestVertex(m, Vec3(-20, -5, 45)), Body::Palm), 1.0f);
  // The skin over a PIP joint blends the two phalanges it joins.
  const Vec3 pip = bind.landmarks[index(Landmark::MiddlePip)] + Vec3(-10, 0, 0);
  const std::size_t v = nearestVertex(m, pip);
  EXPECT_GT(weightOf(m, v, Body::MiddleProximal), 0.2f);
  EXPECT_GT(weightOf(m, v, Body::MiddleMiddle), 0.2f);
}

TEST(HandMesh, NailsSitOnTheBackOfEachDistalPhalanx) {
  const HandMesh& mesh = standardHandMesh();
  const HandPose bind = bindPose(HandModel::standard(), Side::Right);
  for (Body distal : {Body::ThumbDistal, Body::IndexDistal, Body::MiddleDistal, Body::RingDistal,
                      Body::PinkyDistal}) {
    const Transform& frame = bind.bodies[index(distal)];
    int on_nail = 0;
    for (std::size_t i = 0; i < mesh.skin.vertexCount(); ++i) {
      if (mesh.skin.nail[i] < 0.9f || weightOf(mesh.skin, i, distal) < 0.99f) continue;
      ++on_nail;
      // The nail side of every digit is its local -x (hand_field.cpp).
      const Vec3 n = frame.rotation.transpose() * mesh.skin.normals[i].cast<double>();
      EXPECT_LT(n.x(), 0.0) << kBodyNames[index(distal)];
    }
    EXPECT_GT(on_nail, 10) << kBodyNames[index(distal)];
  }
}

TEST(HandMesh, LeftIsTheMirrorImageOfRight) {
  const HandMesh& right = standardHandMesh(Side::Right);
  const HandMesh& left = standardHandMesh(Side::Left);
  EXPECT_EQ(left.side, Side::Left);
  ASSERT_EQ(left.skin.vertexCount(), right.skin.vertexCount());
  for (std::size_t i = 0; i < right.skin.vertexCount(); ++i) {
    const Eigen::Vector3f& r = right.skin.positions[i];
    EXPECT_EQ(left.skin.positions[i], Eigen::Vector3f(r.x(), -r.y(), r.z()));
  }
  const MeshTopology t = meshTopology(left.skin.vertexCount(), left.skin.triangles);
  EXPECT_TRUE(t.closedManifold());
  EXPECT_NEAR(signedVolume(left.skin.positions, left.skin.triangles),
              signedVolume(right.skin.positions, right.skin.triangles), 1e-3);
  // The left bind pose is the left neutral hand: each left landmark is
  // inside the left mesh.
  const HandPose bind = bindPose(HandModel::standard(), Side::Left);
  EXPECT_GT(windingNumber(left.skin, bind.landmarks[index(Landmark::IndexPip)]), 0.5);
  EXPECT_EQ(mirrored(left).skin.positions, right.skin.positions);
  // The nails go with the vertices (the left hand's nails are the right's).
  ASSERT_EQ(right.skin.nail.size(), right.skin.vertexCount());
  EXPECT_EQ(left.skin.nail, right.skin.nail);
}

TEST(HandMesh, FollowsTheHandSize) {
  HandModelSettings big;
  big.hand_length_mm *= 1.15;
  big.hand_breadth_mm *= 1.15;
  const HandModel model = HandModel::create(big).value();
  const HandMesh mesh = buildHandMesh(model).value();
  const SkinnedMesh& small = standardHandMesh().skin;
  EXPECT_TRUE(meshTopology(mesh.skin.vertexCount(), mesh.skin.triangles).closedManifold());
  // Volume scales with the cube of the size, up to the polygonisation.
  const double ratio = signedVolume(mesh.skin.positions, mesh.skin.triangles) /
                       signedVolume(small.positions, small.triangles);
  EXPECT_NEAR(ratio, std::pow(1.15, 3), 0.03 * std::pow(1.15, 3));
  // The middle fingertip is on the bigger hand's skin.
  const HandPose bind = bindPose(model, Side::Right);
  const Vec3 tip = bind.landmarks[index(Landmark::MiddleTip)];
  const Vec3 axis = (tip - bind.landmarks[index(Landmark::MiddleDip)]).normalized();
  EXPECT_GT(windingNumber(mesh.skin, tip - 1.5 * axis), 0.5);
  EXPECT_LT(windingNumber(mesh.skin, tip + 1.5 * axis), 0.5);
}

TEST(HandMesh, RejectsInvalidSettings) {
  HandMeshSettings s;
  s.cell_mm = 0.01;
  const Result<HandMesh> r = buildHandMesh(HandModel::standard(), s);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("cell_mm"), std::string::npos);
}

TEST(MeshTopology, DetectsHolesAndFlippedTriangles) {
  // A tetrahedron, wound outward.
  std::vector<std::array<std::uint32_t, 3>> tet = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  std::vector<Eigen::Vector3f> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_TRUE(meshTopology(4, tet).closedManifold());
  EXPECT_NEAR(signedVolume(p, tet), 1.0 / 6.0, 1e-9);
  auto flipped = tet;
  std::swap(flipped[0][1], flipped[0][2]);
  EXPECT_EQ(meshTopology(4, flipped).misoriented_edges, 3u);
  auto open = tet;
  open.pop_back();
  EXPECT_EQ(meshTopology(4, open).boundary_edges, 3u);
}

}  // namespace
}  // namespace handshape
