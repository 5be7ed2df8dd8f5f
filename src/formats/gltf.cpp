// glTF 2.0 writer (docs/file_formats.md, "glTF"). Rules followed, from the
// Khronos glTF 2.0 specification (Skins, Skinned Mesh Attributes,
// Animations): inverse bind matrices are float MAT4, column-major, one per
// joint in skin.joints order, in a bufferView without byteStride or target;
// the skinned-mesh node sits at the scene root with no transform (only the
// joints move it); JOINTS_0 unsigned byte VEC4, WEIGHTS_0 float VEC4 summing
// to 1 with unused slots (joint 0, weight 0); POSITION has min/max; animation
// input is float seconds, strictly increasing, with min/max; rotation output
// is xyzw unit quaternions; each (node, path) is targeted once.

#include "handshape/formats/gltf.h"

#include "handshape/core/assert.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/mesh/hand_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <tiny_gltf.h>

namespace handshape {
namespace {

constexpr double kMetresPerMm = 1e-3;
constexpr std::array<Landmark, 5> kTips = {Landmark::ThumbTip, Landmark::IndexTip,
                                           Landmark::MiddleTip, Landmark::RingTip,
                                           Landmark::PinkyTip};
constexpr std::array<Body, 5> kDistal = {Body::ThumbDistal, Body::IndexDistal, Body::MiddleDistal,
                                         Body::RingDistal, Body::PinkyDistal};
constexpr std::array<const char*, 5> kTipNames = {"thumb_tip", "index_tip", "middle_tip",
                                                  "ring_tip", "pinky_tip"};

// A body transform (palm frame, mm) in file axes and metres.
struct FileTransform {
  Mat3 rotation;
  Vec3 translation;
};

FileTransform toFile(const Transform& t) {
  const Mat3 a = palmToYUp();
  return {a * t.rotation * a.transpose(), a * t.translation * kMetresPerMm};
}

// Nodes: 0..15 the bodies (Body order), 16..20 the fingertips, then the
// forearm, the scene root and the palm's parent (docs/file_formats.md, "glTF"),
// then the mesh node if there is a mesh.
constexpr std::size_t kForearmNode = kBodyCount + kTips.size();
// The forearm's slot in LocalPose, after the 16 bodies.
constexpr std::size_t kForearmSlot = kBodyCount;
constexpr std::size_t kAnimatedNodes = kBodyCount + 1;

int nodeOfSlot(std::size_t slot) {
  return static_cast<int>(slot == kForearmSlot ? kForearmNode : slot);
}

Quat unitQuat(const Mat3& r) {
  Quat q(r);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return q;
}

// Node-local TRS of every body and of the forearm: the joint centre in the
// parent's frame and the rotation relative to the parent (file axes,
// metres). The palm's parent is the forearm, so its rotation is the wrist's
// (forearmFromPalm); the forearm's is its world transform.
struct LocalPose {
  std::array<Quat, kAnimatedNodes> rotation;
  std::array<Vec3, kAnimatedNodes> translation;
};

LocalPose localPose(const HandPose& pose) {
  LocalPose out;
  const FileTransform forearm = toFile(pose.forearm);
  for (std::size_t b = 0; b < kBodyCount; ++b) {
    const FileTransform child = toFile(pose.bodies[b]);
    const FileTransform parent =
        kBodyParents[b] >= 0 ? toFile(pose.bodies[static_cast<std::size_t>(kBodyParents[b])])
                             : forearm;
    out.rotation[b] = unitQuat(parent.rotation.transpose() * child.rotation);
    out.translation[b] = parent.rotation.transpose() * (child.translation - parent.translation);
  }
  out.rotation[kForearmSlot] = unitQuat(forearm.rotation);
  out.translation[kForearmSlot] = forearm.translation;
  return out;
}

// The document under construction: one buffer, one bufferView per accessor.
class Builder {
 public:
  tinygltf::Model model;

  Builder() {
    model.asset.version = "2.0";
    model.asset.generator = "handshape";
    model.buffers.emplace_back();
  }

  // Appends raw bytes as a bufferView (4-byte aligned) and returns its index.
  int view(const void* data, std::size_t bytes, int target) {
    std::vector<unsigned char>& buf = model.buffers[0].data;
    while (buf.size() % 4 != 0) buf.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = buf.size();
    v.byteLength = bytes;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(data);
    buf.insert(buf.end(), p, p + bytes);
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size()) - 1;
  }

  template <class T>
  int accessor(const std::vector<T>& values, int component_type, int type, std::size_t count,
               int target, std::vector<double> min = {}, std::vector<double> max = {}) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * sizeof(T), target);
    a.byteOffset = 0;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    a.normalized = false;
    a.minValues = std::move(min);
    a.maxValues = std::move(max);
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size()) - 1;
  }
};

std::vector<double> toVector(const Quat& q) { return {q.x(), q.y(), q.z(), q.w()}; }
std::vector<double> toVector(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The nodes 0..15 (joints), 16..20 (fingertips) and the forearm
// (kForearmNode); the mesh node follows if there is a mesh.
void addNodes(Builder& b, const HandPose& pose) {
  const LocalPose local = localPose(pose);
  for (std::size_t i = 0; i < kBodyCount; ++i) {
    tinygltf::Node n;
    n.name = std::string(kBodyNames[i]);
    n.rotation = toVector(local.rotation[i]);
    if (!local.translation[i].isZero(0.0)) n.translation = toVector(local.translation[i]);
    b.model.nodes.push_back(n);
  }
  for (std::size_t i = 1; i < kBodyCount; ++i)
    b.model.nodes[static_cast<std::size_t>(kBodyParents[i])].children.push_back(
        static_cast<int>(i));
  for (std::size_t t = 0; t < kTips.size(); ++t) {
    const auto distal = static_cast<std::size_t>(kDistal[t]);
    const FileTransform d = toFile(pose.bodies[distal]);
    const Vec3 tip = palmToYUp() * pose.landmarks[index(kTips[t])] * kMetresPerMm;
    tinygltf::Node n;
    n.name = kTipNames[t];
    n.translation = toVector(Vec3(d.rotation.transpose() * (tip - d.translation)));
    b.model.nodes.push_back(n);
    b.model.nodes[distal].children.push_back(static_cast<int>(b.model.nodes.size()) - 1);
  }
  tinygltf::Node forearm;
  forearm.name = "forearm";
  forearm.rotation = toVector(local.rotation[kForearmSlot]);
  if (!local.translation[kForearmSlot].isZero(0.0))
    forearm.translation = toVector(local.translation[kForearmSlot]);
  forearm.children.push_back(0);
  HANDSHAPE_ASSERT(b.model.nodes.size() == kForearmNode, "the forearm follows the fingertips");
  b.model.nodes.push_back(forearm);
}

// Adds the mesh, the skin and the mesh node (at the scene root).
void addSkinnedMesh(Builder& b, const SkinnedMesh& mesh, const HandPose& bind,
                    const GltfSettings& settings) {
  const Mat3 a = palmToYUp();
  const std::size_t n = mesh.vertexCount();
  std::vector<float> positions(3 * n), normals(3 * n), weights(4 * n);
  std::vector<std::uint8_t> joints(4 * n);
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()),
      hi(3, -std::numeric_limits<double>::infinity());
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 p = a * mesh.positions[v].cast<double>() * kMetresPerMm;
    const Vec3 nrm = (a * mesh.normals[v].cast<double>()).normalized();
    for (int k = 0; k < 3; ++k) {
      const float pf = static_cast<float>(p[k]);
      positions[3 * v + static_cast<std::size_t>(k)] = pf;
      normals[3 * v + static_cast<std::size_t>(k)] = static_cast<float>(nrm[k]);
      // min/max must equal the stored floats exactly (validator rule).
      lo[static_cast<std::size_t>(k)] =
          std::min(lo[static_cast<std::size_t>(k)], static_cast<double>(pf));
      hi[static_cast<std::size_t>(k)] =
          std::max(hi[static_cast<std::size_t>(k)], static_cast<double>(pf));
    }
    // Normalise the weights so their float sum is 1 to within half an ulp:
    // the largest takes up the rounding of the others. Unused slots become
    // joint 0 with weight 0.
    const auto& w = mesh.weights[v];
    double sum = 0;
    for (float x : w) sum += static_cast<double>(x);
    std::size_t largest = 0;
    for (std::size_t k = 1; k < 4; ++k)
      if (w[k] > w[largest]) largest = k;
    double others = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const float x = static_cast<float>(static_cast<double>(w[k]) / sum);
      joints[4 * v + k] = x > 0 ? mesh.joints[v][k] : 0;
      weights[4 * v + k] = x;
      if (k != largest) others += static_cast<double>(x);
    }
    weights[4 * v + largest] = static_cast<float>(1.0 - others);
    joints[4 * v + largest] = mesh.joints[v][largest];
  }
  const bool wide = n > 65535;
  std::vector<std::uint16_t> idx16;
  std::vector<std::uint32_t> idx32;
  for (const auto& t : mesh.triangles)
    for (std::uint32_t i : t) {
      if (wide)
        idx32.push_back(i);
      else
        idx16.push_back(static_cast<std::uint16_t>(i));
    }

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] =
      b.accessor(positions, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n,
                 TINYGLTF_TARGET_ARRAY_BUFFER, lo, hi);
  prim.attributes["NORMAL"] = b.accessor(normals, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                         n, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["JOINTS_0"] = b.accessor(joints, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                           TINYGLTF_TYPE_VEC4, n, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["WEIGHTS_0"] = b.accessor(weights, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                            TINYGLTF_TYPE_VEC4, n, TINYGLTF_TARGET_ARRAY_BUFFER);
  const std::size_t index_count = 3 * mesh.triangles.size();
  prim.indices =
      wide ? b.accessor(idx32, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                        index_count, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER)
           : b.accessor(idx16, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR,
                        index_count, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);

  // Nails as vertex colours (glTF multiplies COLOR_0 into the base colour):
  // every viewer shows them, no extension or texture needed.
  const bool nails = !mesh.nail.empty();
  if (nails) {
    std::vector<float> colors(3 * n);
    for (std::size_t v = 0; v < n; ++v) {
      const double s = static_cast<double>(look::nailShare(mesh.nail[v]));
      for (std::size_t c = 0; c < 3; ++c)
        colors[3 * v + c] =
            static_cast<float>((1 - s) * settings.skin_color[c] + s * settings.nail_color[c]);
    }
    prim.attributes["COLOR_0"] = b.accessor(colors, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                            TINYGLTF_TYPE_VEC3, n, TINYGLTF_TARGET_ARRAY_BUFFER);
  }

  tinygltf::Material skin_material;
  skin_material.name = "skin";
  if (nails)
    skin_material.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
  else
    skin_material.pbrMetallicRoughness.baseColorFactor = {
        settings.skin_color[0], settings.skin_color[1], settings.skin_color[2], 1.0};
  skin_material.pbrMetallicRoughness.metallicFactor = 0.0;
  skin_material.pbrMetallicRoughness.roughnessFactor = 0.6;
  b.model.materials.push_back(skin_material);
  prim.material = 0;

  tinygltf::Mesh m;
  m.name = "hand_mesh";
  m.primitives.push_back(prim);
  b.model.meshes.push_back(m);

  // Inverse bind matrices: the inverse of each joint's bind world transform,
  // column-major; the 16 bodies, then the forearm (no vertex is bound to it:
  // SkinnedMesh's joints are bodies, and the forearm stub follows the palm).
  std::vector<float> ibm;
  ibm.reserve(16 * kAnimatedNodes);
  for (std::size_t j = 0; j < kAnimatedNodes; ++j) {
    const FileTransform g = toFile(j == kForearmSlot ? bind.forearm : bind.bodies[j]);
    Eigen::Matrix4d inv = Eigen::Matrix4d::Identity();
    inv.topLeftCorner<3, 3>() = g.rotation.transpose();
    inv.topRightCorner<3, 1>() = -g.rotation.transpose() * g.translation;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm.push_back(static_cast<float>(inv(r, c)));
  }
  tinygltf::Skin skin;
  skin.name = "hand_skin";
  skin.inverseBindMatrices =
      b.accessor(ibm, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4, kAnimatedNodes, 0);
  skin.skeleton = static_cast<int>(kForearmNode);
  for (std::size_t j = 0; j < kAnimatedNodes; ++j) skin.joints.push_back(nodeOfSlot(j));
  b.model.skins.push_back(skin);

  tinygltf::Node node;
  node.name = "hand_mesh";
  node.mesh = 0;
  node.skin = 0;
  b.model.nodes.push_back(node);
}

Result<GltfFile> finish(Builder& b, bool has_mesh, const GltfSettings& settings) {
  tinygltf::Scene scene;
  scene.name = "hand";
  scene.nodes.push_back(static_cast<int>(kForearmNode));
  if (has_mesh) scene.nodes.push_back(static_cast<int>(b.model.nodes.size()) - 1);
  b.model.scenes.push_back(scene);
  b.model.defaultScene = 0;
  if (b.model.buffers[0].data.empty()) b.model.buffers.clear();
  tinygltf::TinyGLTF writer;
  std::ostringstream out;
  if (!writer.WriteGltfSceneToStream(&b.model, out, /*prettyPrint=*/!settings.binary,
                                     /*writeBinary=*/settings.binary))
    return Error{"tinygltf could not write the glTF document"};
  return GltfFile{out.str()};
}

Status checkSettings(const GltfSettings& settings) {
  if (!(settings.fps > 0) || !std::isfinite(settings.fps))
    return Error{"fps: must be a positive number"};
  for (double c : settings.skin_color)
    if (!(c >= 0 && c <= 1)) return Error{"skin colour: components must be in [0, 1]"};
  for (double c : settings.nail_color)
    if (!(c >= 0 && c <= 1)) return Error{"nail colour: components must be in [0, 1]"};
  return Ok{};
}

HandPose neutralPose(const HandModel& model, Side side) {
  HandPose bind;
  poseFromControls(model, HandshapeControls{}, bind, nullptr, {.side = side});
  return bind;
}

Result<SkinnedMesh> preparedMesh(const SkinnedMesh& mesh, Side side, const GltfSettings& settings) {
  if (Status s = validateSkinnedMesh(mesh); !s) return Error{s.error()};
  return settings.mesh_side == side ? mesh : mirrored(mesh);
}

}  // namespace

Status validateSkinnedMesh(const SkinnedMesh& mesh) {
  const std::size_t n = mesh.vertexCount();
  if (n == 0) return Error{"mesh: no vertices"};
  if (mesh.triangles.empty()) return Error{"mesh: no triangles"};
  if (mesh.normals.size() != n || mesh.joints.size() != n || mesh.weights.size() != n)
    return Error{"mesh: " + std::to_string(n) + " positions but " +
                 std::to_string(mesh.normals.size()) + " normals, " +
                 std::to_string(mesh.joints.size()) + " joint sets and " +
                 std::to_string(mesh.weights.size()) + " weight sets"};
  if (n > std::numeric_limits<std::uint32_t>::max()) return Error{"mesh: too many vertices"};
  if (!mesh.nail.empty() && mesh.nail.size() != n)
    return Error{"mesh: " + std::to_string(n) + " positions but " +
                 std::to_string(mesh.nail.size()) + " nail values"};
  for (std::size_t v = 0; v < n; ++v) {
    const std::string where = "mesh vertex " + std::to_string(v);
    if (!mesh.nail.empty() && !(mesh.nail[v] >= 0 && mesh.nail[v] <= 1))
      return Error{where + ": nail coverage is not in [0, 1]"};
    if (!mesh.positions[v].allFinite()) return Error{where + ": position is not finite"};
    if (!mesh.normals[v].allFinite() || mesh.normals[v].norm() < 1e-6f)
      return Error{where + ": normal is zero or not finite"};
    double sum = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const float w = mesh.weights[v][k];
      if (!std::isfinite(w) || w < 0)
        return Error{where + ": weight " + std::to_string(k) + " is negative or not finite"};
      if (w > 0 && mesh.joints[v][k] >= kBodyCount)
        return Error{where + ": joint " + std::to_string(mesh.joints[v][k]) +
                     " is not a body (0..15)"};
      for (std::size_t m = 0; m < k; ++m)
        if (w > 0 && mesh.weights[v][m] > 0 && mesh.joints[v][m] == mesh.joints[v][k])
          return Error{where + ": joint " + std::to_string(mesh.joints[v][k]) + " appears twice"};
      sum += static_cast<double>(w);
    }
    if (!(sum > 0)) return Error{where + ": weights sum to 0"};
  }
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::uint32_t i : mesh.triangles[t])
      if (i >= n)
        return Error{"mesh triangle " + std::to_string(t) + ": vertex " + std::to_string(i) +
                     " out of range (" + std::to_string(n) + " vertices)"};
  return Ok{};
}

Result<GltfFile> gltfFromHandshape(const HandModel& model, const Handshape& handshape,
                                   const SkinnedMesh* mesh, const GltfSettings& settings) {
  if (Status s = checkSettings(settings); !s) return Error{s.error()};
  HandPose pose;
  // Held as its orientation says (the citation form without one).
  poseFromControls(
      model, handshape.controls, pose, nullptr,
      heldPoseOptions(model, handshape.side, handshape.orientation.value_or(HandOrientation{})));
  Builder b;
  addNodes(b, pose);
  if (mesh != nullptr) {
    Result<SkinnedMesh> m = preparedMesh(*mesh, handshape.side, settings);
    if (!m) return Error{m.error()};
    addSkinnedMesh(b, m.value(), neutralPose(model, handshape.side), settings);
  }
  return finish(b, mesh != nullptr, settings);
}

Result<GltfFile> gltfFromSequence(const HandModel& model, const HandshapeSequence& sequence,
                                  const SkinnedMesh* mesh, const GltfSettings& settings) {
  if (Status s = checkSettings(settings); !s) return Error{s.error()};
  HANDSHAPE_ASSERT(!sequence.keys.empty(), "a sequence has at least one key");
  if (Status s = checkAnimationSize(sequence, settings.fps); !s) return Error{s.error()};
  const bool step = sequence.interpolation == Interpolation::Step;
  std::vector<double> times;
  if (step) {
    for (const SequenceKey& k : sequence.keys) times.push_back(k.time);
  } else {
    times = animationTimes(sequence, settings.fps);
  }
  std::vector<LocalPose> samples;
  samples.reserve(times.size());
  HandPose pose;
  // The root turns with the keys' orientations (sampleOrientation).
  const auto options = [&](double t) {
    return heldPoseOptions(model, sequence.side, sampleOrientation(sequence, t),
                           samplePosition(sequence, t));
  };
  for (double t : times) {
    poseFromControls(model, sampleControls(model, sequence, t), pose, nullptr, options(t));
    samples.push_back(localPose(pose));
  }

  Builder b;
  poseFromControls(model, sampleControls(model, sequence, times.front()), pose, nullptr,
                   options(times.front()));
  addNodes(b, pose);
  if (mesh != nullptr) {
    Result<SkinnedMesh> m = preparedMesh(*mesh, sequence.side, settings);
    if (!m) return Error{m.error()};
    addSkinnedMesh(b, m.value(), neutralPose(model, sequence.side), settings);
  }

  std::vector<float> input;
  for (double t : times) input.push_back(static_cast<float>(t));
  for (std::size_t i = 1; i < input.size(); ++i)
    if (!(input[i] > input[i - 1]))
      return Error{"sequence: sample times " + std::to_string(times[i - 1]) + " and " +
                   std::to_string(times[i]) + " s are equal in single precision"};
  tinygltf::Animation anim;
  anim.name = !settings.animation_name.empty() ? settings.animation_name
              : !sequence.name.empty()         ? sequence.name
                                               : "handshape_sequence";
  const int input_accessor =
      b.accessor(input, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, input.size(), 0,
                 {static_cast<double>(input.front())}, {static_cast<double>(input.back())});
  // One sampler (the shared times, `output` per sample) and its channel.
  const auto addChannel = [&](int type, const std::vector<float>& output, int node,
                              const char* path) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input_accessor;
    sampler.output = b.accessor(output, TINYGLTF_COMPONENT_TYPE_FLOAT, type, samples.size(), 0);
    sampler.interpolation = step ? "STEP" : "LINEAR";
    anim.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(anim.samplers.size()) - 1;
    channel.target_node = node;
    channel.target_path = path;
    anim.channels.push_back(channel);
  };
  for (std::size_t j = 0; j < kAnimatedNodes; ++j) {
    std::vector<float> output;
    output.reserve(4 * samples.size());
    Quat previous = samples.front().rotation[j];
    for (const LocalPose& s : samples) {
      Quat q = s.rotation[j];
      // Same hemisphere as the previous key, so slerp takes the short way.
      if (q.dot(previous) < 0) q.coeffs() *= -1.0;
      previous = q;
      for (double c : {q.x(), q.y(), q.z(), q.w()}) output.push_back(static_cast<float>(c));
    }
    addChannel(TINYGLTF_TYPE_VEC4, output, nodeOfSlot(j), "rotation");
  }
  // The root trajectory: the forearm node's translation, only when the
  // sequence has one (a sequence without positions holds the hand at the
  // origin, as before trajectories existed).
  if (sequence.hasTrajectory()) {
    std::vector<float> output;
    output.reserve(3 * samples.size());
    for (const LocalPose& s : samples)
      for (Eigen::Index k = 0; k < 3; ++k)
        output.push_back(static_cast<float>(s.translation[kForearmSlot][k]));
    addChannel(TINYGLTF_TYPE_VEC3, output, static_cast<int>(kForearmNode), "translation");
  }
  b.model.animations.push_back(anim);
  return finish(b, mesh != nullptr, settings);
}

}  // namespace handshape
