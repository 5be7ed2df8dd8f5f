#include "handshape/formats/gltf.h"

#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/mesh/bone_box_mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <tiny_gltf.h>

namespace handshape {
namespace {

// Three floats of a glTF accessor from index i, as doubles (explicitly: clang
// warns of the implicit promotion).
Vec3 vec3At(const std::vector<float>& v, std::size_t i) {
  return {static_cast<double>(v[i]), static_cast<double>(v[i + 1]), static_cast<double>(v[i + 2])};
}

using ::testing::HasSubstr;

// glTF stores single precision: positions of ~0.2 m carry ~1e-8 m of
// rounding, quaternion components ~6e-8. 1e-6 m (1 µm) bounds a chain of
// four float transforms with room to spare and is 100 times tighter than the
// 0.1 mm the real-client checks hold the files to.
constexpr double kFloatPositionM = 1e-6;

tinygltf::Model load(const GltfFile& file, bool binary) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(
                   &model, &err, &warn, reinterpret_cast<const unsigned char*>(file.bytes.data()),
                   static_cast<unsigned int>(file.bytes.size()))
             : loader.LoadASCIIFromString(&model, &err, &warn, file.bytes.data(),
                                          static_cast<unsigned int>(file.bytes.size()), "");
  EXPECT_TRUE(ok) << err;
  EXPECT_TRUE(warn.empty()) << warn;
  return model;
}

template <class T>
std::vector<T> read(const tinygltf::Model& m, int accessor_index, std::size_t components) {
  const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(accessor_index)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const auto& data = m.buffers[static_cast<std::size_t>(v.buffer)].data;
  std::vector<T> out(a.count * components);
  std::memcpy(out.data(), data.data() + v.byteOffset + a.byteOffset, out.size() * sizeof(T));
  return out;
}

Eigen::Matrix4d localMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.rotation.size() == 4)
    m.topLeftCorner<3, 3>() = Quat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2])
                                  .normalized()
                                  .toRotationMatrix();
  if (n.translation.size() == 3)
    m.topRightCorner<3, 1>() = Vec3(n.translation[0], n.translation[1], n.translation[2]);
  return m;
}

// World matrices of every node from the stored TRS, walking the hierarchy.
std::vector<Eigen::Matrix4d> worldMatrices(const tinygltf::Model& m) {
  std::vector<Eigen::Matrix4d> world(m.nodes.size(), Eigen::Matrix4d::Identity());
  std::vector<std::pair<int, Eigen::Matrix4d>> stack;
  for (int root : m.scenes[0].nodes) stack.emplace_back(root, Eigen::Matrix4d::Identity());
  while (!stack.empty()) {
    auto [i, parent] = stack.back();
    stack.pop_back();
    world[static_cast<std::size_t>(i)] = parent * localMatrix(m.nodes[static_cast<std::size_t>(i)]);
    for (int c : m.nodes[static_cast<std::size_t>(i)].children)
      stack.emplace_back(c, world[static_cast<std::size_t>(i)]);
  }
  return world;
}

Handshape letterD() {
  Handshape h;
  for (Finger f : {Finger::Middle, Finger::Ring, Finger::Pinky}) h.controls.finger(f).bend = 160;
  h.controls.thumb = {.spread = 70, .bend = 100, .mcp = 35, .ip = 40};
  return h;
}

TEST(Gltf, JointNodesReproduceTheModelsFkInYUpMetres) {
  const HandModel& model = HandModel::standard();
  for (Side side : {Side::Right, Side::Left}) {
    Handshape h = letterD();
    h.side = side;
    const SkinnedMesh mesh = boneBoxMesh(model);
    Result<GltfFile> file = gltfFromHandshape(model, h, &mesh);
    ASSERT_TRUE(file.ok()) << file.error();
    const tinygltf::Model m = load(file.value(), true);
    const std::vector<Eigen::Matrix4d> world = worldMatrices(m);
    HandPose pose;
    poseFromControls(model, h.controls, pose, nullptr, {.side = side});
    const Mat3 a = palmToYUp();
    for (std::size_t b = 0; b < kBodyCount; ++b) {
      EXPECT_EQ(m.nodes[b].name, kBodyNames[b]);
      const Vec3 expected = a * pose.bodies[b].translation * 1e-3;
      EXPECT_LT((world[b].topRightCorner<3, 1>() - expected).norm(), kFloatPositionM) << b;
      // The joint frame is the body frame in file axes: the bone runs along +Y.
      const Mat3 r = world[b].topLeftCorner<3, 3>();
      EXPECT_LT((r - a * pose.bodies[b].rotation * a.transpose()).norm(), 1e-9) << b;
    }
    // Fingertip nodes 16..20 sit at the tip landmarks.
    EXPECT_EQ(m.nodes[17].name, "index_tip");
    EXPECT_LT(
        (world[17].topRightCorner<3, 1>() - a * pose.landmarks[index(Landmark::IndexTip)] * 1e-3)
            .norm(),
        kFloatPositionM);
  }
}

// A handshape with an orientation is exported as held (docs/conventions.md,
// "Orientation": the signer's space is the file's): H's fingers point along
// +X (the signer's left) and its palm faces -Z (the signer); the hand-relative
// shape is the same as without the orientation.
TEST(Gltf, AnOrientedHandshapeIsHeldSoInTheFile) {
  const HandModel& model = HandModel::standard();
  Handshape u = letterD();
  Handshape h = u;
  h.orientation = makeOrientation(Vec3::UnitX(), -Vec3::UnitZ()).value();
  const tinygltf::Model mu = load(gltfFromHandshape(model, u, nullptr).value(), true);
  const tinygltf::Model mh = load(gltfFromHandshape(model, h, nullptr).value(), true);
  const std::vector<Eigen::Matrix4d> wu = worldMatrices(mu), wh = worldMatrices(mh);
  const Mat3 palm = wh[0].topLeftCorner<3, 3>();
  EXPECT_LT((palm * Vec3::UnitY() - Vec3::UnitX()).norm(), 1e-6) << "the palm's bone axis (z)";
  EXPECT_LT((palm * Vec3::UnitZ() + Vec3::UnitZ()).norm(), 1e-6) << "out of the palm (x)";
  // Every node relative to the palm is as in the citation form.
  const Eigen::Matrix4d to_u = wu[0].inverse(), to_h = wh[0].inverse();
  for (std::size_t n = 0; n < mh.nodes.size(); ++n)
    EXPECT_LT(
        ((to_h * wh[n]).topRightCorner<3, 1>() - (to_u * wu[n]).topRightCorner<3, 1>()).norm(),
        kFloatPositionM)
        << mh.nodes[n].name;
}

// The forearm node is the scene's root and the palm's parent; the palm's
// rotation relative to it is the wrist's (forearmFromPalm, in file axes), and
// the hand keeps its orientation in the world whatever the wrist.
TEST(Gltf, TheForearmIsThePalmsParentAndTheWristItsRotation) {
  const HandModel& model = HandModel::standard();
  const WristAngles wrist{.flexion = -30, .deviation = 15, .forearm_rotation = -70};
  const Mat3 a = palmToYUp();
  for (Side side : {Side::Right, Side::Left}) {
    Handshape h = letterD();
    h.side = side;
    h.orientation = makeOrientation(Vec3(1, 0, 1), Vec3::UnitY(), wrist).value();
    Handshape straight = h;
    straight.orientation->wrist = {};
    const tinygltf::Model m = load(gltfFromHandshape(model, h, nullptr).value(), true);
    const tinygltf::Model ms = load(gltfFromHandshape(model, straight, nullptr).value(), true);
    ASSERT_EQ(m.nodes.size(), 22u);
    EXPECT_EQ(m.scenes[0].nodes, std::vector<int>{21});
    EXPECT_EQ(m.nodes[21].name, "forearm");
    EXPECT_EQ(m.nodes[21].children, std::vector<int>{0});
    EXPECT_TRUE(m.nodes[0].translation.empty()) << "the palm sits at the forearm's origin";
    const Mat3 wrist_file = localMatrix(m.nodes[0]).topLeftCorner<3, 3>();
    Mat3 expected = forearmFromPalm(wrist);
    if (side == Side::Left) {  // the mirror S R S (docs/conventions.md, "Left hand")
      const Mat3 mirror = Vec3(1, -1, 1).asDiagonal();
      expected = mirror * expected * mirror;
    }
    EXPECT_LT((wrist_file - a * expected * a.transpose()).norm(), 1e-6);
    // The forearm's +Y (its z) points along the forearm toward the hand: the
    // palm's bone axis with a straight wrist, turned by the wrist otherwise.
    const std::vector<Eigen::Matrix4d> w = worldMatrices(m), ws = worldMatrices(ms);
    EXPECT_LT((w[0] - ws[0]).norm(), 1e-6) << "the hand is where its orientation puts it";
    EXPECT_LT((w[21].topLeftCorner<3, 3>() * wrist_file - w[0].topLeftCorner<3, 3>()).norm(), 1e-6);
    EXPECT_LT((ws[21] - ws[0]).norm(), 1e-6)
        << "a straight wrist: the forearm's frame is the palm's";
    EXPECT_GT((w[21] - ws[21]).norm(), 0.5);
  }
}

TEST(Gltf, SkinHasInverseBindMatricesOfTheNeutralPose) {
  const HandModel& model = HandModel::standard();
  const SkinnedMesh mesh = boneBoxMesh(model);
  Result<GltfFile> file = gltfFromHandshape(model, letterD(), &mesh, {.binary = false});
  ASSERT_TRUE(file.ok()) << file.error();
  const tinygltf::Model m = load(file.value(), false);
  ASSERT_EQ(m.skins.size(), 1u);
  const tinygltf::Skin& skin = m.skins[0];
  // The 16 bodies, then the forearm (node 21, after the five fingertips).
  ASSERT_EQ(skin.joints.size(), 17u);
  EXPECT_EQ(skin.joints[16], 21);
  EXPECT_EQ(m.nodes[21].name, "forearm");
  EXPECT_EQ(skin.skeleton, 21);
  const std::vector<float> ibm = read<float>(m, skin.inverseBindMatrices, 16);
  ASSERT_EQ(ibm.size(), 17u * 16u);
  HandPose bind;
  poseFromControls(model, HandshapeControls{}, bind);
  const Mat3 a = palmToYUp();
  for (std::size_t j = 0; j < 16; ++j) {
    Eigen::Matrix4d inverse;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        inverse(r, c) = static_cast<double>(
            ibm[16 * j + 4 * static_cast<std::size_t>(c) + static_cast<std::size_t>(r)]);
    Eigen::Matrix4d bind_world = Eigen::Matrix4d::Identity();
    bind_world.topLeftCorner<3, 3>() = a * bind.bodies[j].rotation * a.transpose();
    bind_world.topRightCorner<3, 1>() = a * bind.bodies[j].translation * 1e-3;
    EXPECT_LT((inverse * bind_world - Eigen::Matrix4d::Identity()).norm(), 1e-6) << j;
  }
  // The skinned-mesh node is a scene root without a transform.
  const tinygltf::Node& mesh_node = m.nodes.back();
  EXPECT_EQ(mesh_node.skin, 0);
  EXPECT_TRUE(mesh_node.translation.empty() && mesh_node.rotation.empty());
  EXPECT_EQ(m.scenes[0].nodes, (std::vector<int>{21, static_cast<int>(m.nodes.size()) - 1}));
  // The forearm's bind pose is the palm's frame (a straight wrist).
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(static_cast<double>(
                      ibm[16 * 16 + 4 * static_cast<std::size_t>(c) + static_cast<std::size_t>(r)]),
                  r == c ? 1.0 : 0.0, 1e-7);
}

TEST(Gltf, WeightsSumToOneInSinglePrecisionAndUnusedSlotsAreJointZero) {
  const HandModel& model = HandModel::standard();
  SkinnedMesh mesh = boneBoxMesh(model);
  // Weights that do not sum to 1 and an unused slot naming a joint.
  mesh.weights[30] = {0.3f, 0.3f, 0.3f, 0.0f};
  mesh.joints[30] = {4, 5, 6, 9};
  Result<GltfFile> file = gltfFromHandshape(model, Handshape{}, &mesh);
  ASSERT_TRUE(file.ok()) << file.error();
  const tinygltf::Model m = load(file.value(), true);
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  const std::vector<float> w = read<float>(m, p.attributes.at("WEIGHTS_0"), 4);
  const std::vector<std::uint8_t> j = read<std::uint8_t>(m, p.attributes.at("JOINTS_0"), 4);
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    double sum = 0;
    int nonzero = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      sum += static_cast<double>(w[4 * v + k]);
      nonzero += w[4 * v + k] > 0 ? 1 : 0;
      if (w[4 * v + k] == 0) {
        EXPECT_EQ(j[4 * v + k], 0) << v;
      }
    }
    // The Khronos validator's bound for float weights.
    EXPECT_LE(std::abs(sum - 1.0), 2e-7 * nonzero) << v;
  }
  EXPECT_NEAR(w[4 * 30], 1.0f / 3.0f, 1e-7);
}

TEST(Gltf, LeftHandMeshIsMirroredWithOutwardWinding) {
  const HandModel& model = HandModel::standard();
  const SkinnedMesh mesh = boneBoxMesh(model);
  Handshape left;
  left.side = Side::Left;
  Result<GltfFile> file = gltfFromHandshape(model, left, &mesh);
  ASSERT_TRUE(file.ok()) << file.error();
  const tinygltf::Model m = load(file.value(), true);
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  const std::vector<float> pos = read<float>(m, p.attributes.at("POSITION"), 3);
  const std::vector<float> nrm = read<float>(m, p.attributes.at("NORMAL"), 3);
  const std::vector<std::uint16_t> idx = read<std::uint16_t>(m, p.indices, 1);
  const Mat3 a = palmToYUp();
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    Vec3 mirrored = mesh.positions[v].cast<double>();
    mirrored.y() = -mirrored.y();
    const Vec3 expected = a * mirrored * 1e-3;
    EXPECT_LT((vec3At(pos, 3 * v) - expected).norm(), 1e-7);
  }
  const auto vertex = [&](std::uint16_t i) { return vec3At(pos, 3u * i); };
  for (std::size_t t = 0; t < idx.size(); t += 3) {
    const Vec3 face =
        (vertex(idx[t + 1]) - vertex(idx[t])).cross(vertex(idx[t + 2]) - vertex(idx[t]));
    const Vec3 n = vec3At(nrm, 3u * idx[t]);
    EXPECT_GT(face.dot(n), 0) << "triangle " << t / 3 << " is wound inward";
  }
}

// Nails reach every glTF viewer as vertex colours: the skin colour where a
// vertex has no nail, the nail colour where it is all nail, blended by the
// look's nailShare between, under a white base colour; the left hand keeps
// them. A mesh without nail coverage keeps the skin as its base colour.
TEST(Gltf, NailsAreVertexColoursOverAWhiteBase) {
  const HandModel& model = HandModel::standard();
  SkinnedMesh mesh = boneBoxMesh(model);
  const std::size_t n = mesh.vertexCount();
  mesh.nail.resize(n);
  for (std::size_t v = 0; v < n; ++v) mesh.nail[v] = static_cast<float>(v % 11) / 10.0f;
  const GltfSettings settings;
  for (Side side : {Side::Right, Side::Left}) {
    Handshape h;
    h.side = side;
    Result<GltfFile> file = gltfFromHandshape(model, h, &mesh, settings);
    ASSERT_TRUE(file.ok()) << file.error();
    const tinygltf::Model m = load(file.value(), true);
    const tinygltf::Primitive& p = m.meshes[0].primitives[0];
    ASSERT_TRUE(p.attributes.count("COLOR_0"));
    EXPECT_THAT(m.materials[0].pbrMetallicRoughness.baseColorFactor,
                ::testing::ElementsAre(1.0, 1.0, 1.0, 1.0));
    const std::vector<float> colors = read<float>(m, p.attributes.at("COLOR_0"), 3);
    ASSERT_EQ(colors.size(), 3 * n);
    for (std::size_t v = 0; v < n; ++v) {
      const double s = static_cast<double>(look::nailShare(mesh.nail[v]));
      for (std::size_t c = 0; c < 3; ++c)
        EXPECT_NEAR(static_cast<double>(colors[3 * v + c]),
                    (1 - s) * settings.skin_color[c] + s * settings.nail_color[c], 1e-6);
    }
  }
  // Where the nail is whole the colour is the nail's; bare skin, the skin's.
  EXPECT_EQ(look::nailShare(0.0f), 0.0f);
  EXPECT_EQ(look::nailShare(1.0f), 1.0f);

  mesh.nail.clear();
  const tinygltf::Model plain = load(gltfFromHandshape(model, Handshape{}, &mesh).value(), true);
  EXPECT_FALSE(plain.meshes[0].primitives[0].attributes.count("COLOR_0"));
  EXPECT_NEAR(plain.materials[0].pbrMetallicRoughness.baseColorFactor[0], settings.skin_color[0],
              1e-12);
}

TEST(Gltf, ANailValueOutsideZeroToOneIsRefusedNamingTheVertex) {
  const HandModel& model = HandModel::standard();
  SkinnedMesh mesh = boneBoxMesh(model);
  mesh.nail.assign(mesh.vertexCount(), 0.0f);
  mesh.nail[7] = 1.5f;
  Result<GltfFile> file = gltfFromHandshape(model, Handshape{}, &mesh);
  ASSERT_FALSE(file.ok());
  EXPECT_THAT(file.error(), HasSubstr("mesh vertex 7: nail coverage"));
  mesh.nail.resize(3);
  EXPECT_THAT(gltfFromHandshape(model, Handshape{}, &mesh).error(), HasSubstr("nail values"));
}

// The exported skin is the look's, the same as the native renders'.
TEST(Gltf, TheDefaultColoursAreTheLooksInLinearRgb) {
  const GltfSettings settings;
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_NEAR(settings.skin_color[c], static_cast<double>(look::srgbToLinear(look::kSkinSrgb[c])),
                1e-12);
    EXPECT_NEAR(settings.nail_color[c], static_cast<double>(look::srgbToLinear(look::kNailSrgb[c])),
                1e-12);
  }
  EXPECT_NEAR(static_cast<double>(look::srgbToLinear(0.5f)), 0.2140, 1e-4);  // IEC 61966-2-1
}

HandshapeSequence sequence(Interpolation interpolation) {
  HandshapeSequence seq;
  seq.name = "wave";
  seq.interpolation = interpolation;
  SequenceKey a, b, c;
  a.time = 0.0;
  b.time = 0.5;
  c.time = 1.2;
  for (Finger f : kFingers) b.handshape.controls.finger(f).bend = 200;
  b.handshape.controls.thumb = {.spread = 90, .bend = 120, .mcp = 50, .ip = 80};
  c.handshape.controls.thumb.bend = -25;
  seq.keys = {a, b, c};
  return seq;
}

TEST(Gltf, AnimationSharesOneTimeAccessorAndKeepsQuaternionsInOneHemisphere) {
  const HandModel& model = HandModel::standard();
  const SkinnedMesh mesh = boneBoxMesh(model);
  const HandshapeSequence seq = sequence(Interpolation::Smooth);
  Result<GltfFile> file = gltfFromSequence(model, seq, &mesh, {.fps = 30});
  ASSERT_TRUE(file.ok()) << file.error();
  const tinygltf::Model m = load(file.value(), true);
  ASSERT_EQ(m.animations.size(), 1u);
  const tinygltf::Animation& anim = m.animations[0];
  EXPECT_EQ(anim.name, "wave");
  // A rotation per body, then the forearm's (node 21).
  ASSERT_EQ(anim.channels.size(), 17u);
  const int input = anim.samplers[0].input;
  for (std::size_t c = 0; c < 17; ++c) {
    EXPECT_EQ(anim.channels[c].target_path, "rotation");
    EXPECT_EQ(anim.channels[c].target_node, c < 16 ? static_cast<int>(c) : 21);
    EXPECT_EQ(anim.samplers[static_cast<std::size_t>(anim.channels[c].sampler)].input, input);
    EXPECT_EQ(anim.samplers[c].interpolation, "LINEAR");
  }
  const tinygltf::Accessor& in = m.accessors[static_cast<std::size_t>(input)];
  const std::vector<float> times = read<float>(m, input, 1);
  ASSERT_EQ(times.size(), animationTimes(seq, 30).size());
  EXPECT_EQ(in.minValues, std::vector<double>{0.0});
  EXPECT_NEAR(in.maxValues[0], 1.2, 1e-6);
  for (std::size_t i = 1; i < times.size(); ++i) EXPECT_GT(times[i], times[i - 1]);
  for (std::size_t c = 0; c < 17; ++c) {
    const std::vector<float> q = read<float>(m, anim.samplers[c].output, 4);
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double norm =
          Eigen::Vector4d(static_cast<double>(q[4 * k]), static_cast<double>(q[4 * k + 1]),
                          static_cast<double>(q[4 * k + 2]), static_cast<double>(q[4 * k + 3]))
              .norm();
      EXPECT_NEAR(norm, 1.0, 1e-6);
      if (k > 0) {
        double dot = 0;
        for (std::size_t i = 0; i < 4; ++i)
          dot += static_cast<double>(q[4 * k + i]) * static_cast<double>(q[4 * (k - 1) + i]);
        EXPECT_GE(dot, 0) << "joint " << c << " key " << k;
      }
    }
  }
}

// A root trajectory (SequenceKey::position) animates the forearm node's
// translation: the wrist's centre in the signer's space, in metres; without
// one the animation has rotations only.
TEST(Gltf, ARootTrajectoryAnimatesTheForearmsTranslation) {
  const HandModel& model = HandModel::standard();
  HandshapeSequence seq = sequence(Interpolation::Linear);
  {
    const tinygltf::Model m = load(gltfFromSequence(model, seq, nullptr).value(), true);
    for (const tinygltf::AnimationChannel& c : m.animations[0].channels)
      EXPECT_EQ(c.target_path, "rotation");
  }
  seq.keys[1].position = Vec3(-150, 40, 200);
  const tinygltf::Model m = load(gltfFromSequence(model, seq, nullptr, {.fps = 10}).value(), true);
  const tinygltf::Animation& anim = m.animations[0];
  ASSERT_EQ(anim.channels.size(), 18u);
  const tinygltf::AnimationChannel& c = anim.channels.back();
  EXPECT_EQ(c.target_path, "translation");
  EXPECT_EQ(c.target_node, 21);
  const tinygltf::AnimationSampler& sampler = anim.samplers[static_cast<std::size_t>(c.sampler)];
  const std::vector<float> times = read<float>(m, sampler.input, 1);
  const std::vector<float> xyz = read<float>(m, sampler.output, 3);
  ASSERT_EQ(xyz.size(), 3 * times.size());
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Vec3 expected = samplePosition(seq, static_cast<double>(times[k])) * 1e-3;
    const Vec3 got(static_cast<double>(xyz[3 * k]), static_cast<double>(xyz[3 * k + 1]),
                   static_cast<double>(xyz[3 * k + 2]));
    EXPECT_LT((got - expected).norm(), kFloatPositionM) << times[k];
  }
}

TEST(Gltf, StepSequencesUseStepSamplersAtTheKeyTimes) {
  const HandModel& model = HandModel::standard();
  Result<GltfFile> file = gltfFromSequence(model, sequence(Interpolation::Step), nullptr);
  ASSERT_TRUE(file.ok()) << file.error();
  const tinygltf::Model m = load(file.value(), true);
  EXPECT_TRUE(m.meshes.empty());
  EXPECT_TRUE(m.skins.empty());
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_EQ(m.animations[0].samplers[0].interpolation, "STEP");
  EXPECT_EQ(read<float>(m, m.animations[0].samplers[0].input, 1),
            (std::vector<float>{0.0f, 0.5f, 1.2f}));
}

TEST(Gltf, InvalidMeshesAreErrorsNamingTheVertex) {
  const HandModel& model = HandModel::standard();
  const SkinnedMesh good = boneBoxMesh(model);
  ASSERT_TRUE(validateSkinnedMesh(good).ok());
  const auto errorOf = [&](auto&& edit) {
    SkinnedMesh m = good;
    edit(m);
    Result<GltfFile> r = gltfFromHandshape(model, Handshape{}, &m);
    return r.ok() ? std::string("no error") : r.error();
  };
  EXPECT_THAT(errorOf([](SkinnedMesh& m) {
                m.weights[7] = {0, 0, 0, 0};
              }),
              HasSubstr("mesh vertex 7: weights sum to 0"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) { m.weights[8][1] = -0.5f; }),
              HasSubstr("mesh vertex 8: weight 1 is negative"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) {
                m.joints[9] = {3, 16, 0, 0};
                m.weights[9] = {0.5f, 0.5f, 0, 0};
              }),
              HasSubstr("mesh vertex 9: joint 16 is not a body"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) {
                m.joints[10] = {3, 3, 0, 0};
                m.weights[10] = {0.5f, 0.5f, 0, 0};
              }),
              HasSubstr("mesh vertex 10: joint 3 appears twice"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) { m.positions[11].x() = std::nanf(""); }),
              HasSubstr("mesh vertex 11: position is not finite"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) { m.normals[12].setZero(); }),
              HasSubstr("mesh vertex 12: normal is zero"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) { m.triangles[5][2] = 100000; }),
              HasSubstr("mesh triangle 5: vertex 100000 out of range"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) { m.normals.pop_back(); }),
              HasSubstr("384 positions but 383 normals"));
  EXPECT_THAT(errorOf([](SkinnedMesh& m) { m = SkinnedMesh{}; }), HasSubstr("no vertices"));
  Result<GltfFile> bad_fps =
      gltfFromSequence(model, sequence(Interpolation::Linear), nullptr, {.fps = 0});
  ASSERT_FALSE(bad_fps.ok());
  EXPECT_THAT(bad_fps.error(), HasSubstr("fps"));
}

TEST(BoneBoxMesh, ClosedBoxesWithOutwardNormalsAndBlendedJoints) {
  const HandModel& model = HandModel::standard();
  const SkinnedMesh mesh = boneBoxMesh(model);
  ASSERT_EQ(mesh.vertexCount(), 16u * 24u);
  ASSERT_EQ(mesh.triangles.size(), 16u * 12u);
  ASSERT_TRUE(validateSkinnedMesh(mesh).ok());
  for (const auto& t : mesh.triangles) {
    const Vec3 p0 = mesh.positions[t[0]].cast<double>();
    const Vec3 face =
        (mesh.positions[t[1]].cast<double>() - p0).cross(mesh.positions[t[2]].cast<double>() - p0);
    EXPECT_GT(face.dot(mesh.normals[t[0]].cast<double>()), 0);
  }
  int blended = 0;
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    EXPECT_FLOAT_EQ(
        mesh.weights[v][0] + mesh.weights[v][1] + mesh.weights[v][2] + mesh.weights[v][3], 1.0f);
    if (mesh.weights[v][1] > 0) {
      ++blended;
      EXPECT_EQ(mesh.joints[v][1], kBodyParents[mesh.joints[v][0]]);
    }
  }
  // Each of the 15 digit boxes has its proximal cap (4) and the proximal
  // corners of its 4 sides (8) blended with the parent.
  EXPECT_EQ(blended, 15 * 12);
}

}  // namespace
}  // namespace handshape
