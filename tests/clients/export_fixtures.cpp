// Writes the files the real-client checks read (tests/clients/README.md):
// glTF/GLB and BVH exports of a handshape and of a sequence, right and left,
// with and without a mesh, and `expected.json` with what a correct reader
// must compute from them, derived from the model's own FK and an independent
// linear-blend skinning of the same mesh (not from the exporters' output):
//
//   files[i] = {"file", "kind": "gltf" | "bvh", "side", "times": [s...],
//               "bones": {name: [[x, y, z] per time]},       // file axes
//               "tips":  {name: [[x, y, z] per time]},
//               "vertices": [[[x, y, z] per vertex] per time]}  // gltf with mesh
//
// glTF positions are metres, BVH centimetres, both in the Y-up file axes of
// formats/axes.h. Usage: export_fixtures OUTDIR

#include "handshape/animation/letter_movements.h"
#include "handshape/core/file_io.h"
#include "handshape/formats/axes.h"
#include "handshape/formats/bvh.h"
#include "handshape/formats/gltf.h"
#include "handshape/formats/handshape_sequence.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/handshape_library.h"
#include "handshape/mesh/bone_box_mesh.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace handshape {
namespace {

using nlohmann::json;

constexpr std::array<Landmark, 5> kTips = {Landmark::ThumbTip, Landmark::IndexTip,
                                           Landmark::MiddleTip, Landmark::RingTip,
                                           Landmark::PinkyTip};
constexpr std::array<const char*, 5> kTipNames = {"thumb_tip", "index_tip", "middle_tip",
                                                  "ring_tip", "pinky_tip"};

// Key times on a 24 fps grid, so that Blender (scene rate 24) evaluates each
// sample at a whole frame and the LINEAR keys need no interpolation.
HandshapeSequence fingerspelling(Side side, Interpolation interpolation) {
  HandshapeSequence seq;
  seq.name = "open_fist_spread";
  seq.side = side;
  seq.interpolation = interpolation;
  const auto key = [&](double t, auto&& edit) {
    SequenceKey k;
    k.time = t;
    edit(k.handshape.controls);
    seq.keys.push_back(k);
  };
  key(0.0, [](HandshapeControls&) {});
  key(0.25, [](HandshapeControls& c) {  // a fist with the thumb across (S-like)
    for (Finger f : kFingers) c.finger(f).bend = 200;
    c.thumb = {.spread = 60, .bend = 110, .mcp = 40, .ip = 50};
  });
  key(0.5, [](HandshapeControls& c) {  // spread 5 with the thumb opposed
    c.finger(Finger::Index).spread = -20;
    c.finger(Finger::Ring).spread = 15;
    c.finger(Finger::Pinky).spread = 25;
    c.thumb = {.spread = 90, .bend = 90, .mcp = 10, .ip = 10};
  });
  key(1.0, [](HandshapeControls& c) {  // hooked (claw)
    for (Finger f : kFingers) c.finger(f).hook = 100;
    c.thumb = {.spread = 40, .bend = 30, .mcp = 30, .ip = 60};
  });
  return seq;
}

Handshape letterD(Side side) {
  Handshape h;
  h.name = "d";
  h.side = side;
  for (Finger f : {Finger::Middle, Finger::Ring, Finger::Pinky}) h.controls.finger(f).bend = 160;
  h.controls.finger(Finger::Middle).hook = 40;
  h.controls.thumb = {.spread = 70, .bend = 100, .mcp = 35, .ip = 40};
  return h;
}

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// The mesh as bound for `side`: the right-hand mesh, mirrored for a left hand.
SkinnedMesh meshFor(const SkinnedMesh& right, Side side) {
  if (side == Side::Right) return right;
  SkinnedMesh m = right;
  for (auto& p : m.positions) p.y() = -p.y();
  for (auto& n : m.normals) n.y() = -n.y();
  return m;
}

// Linear blend skinning in the palm frame (mm), straight from FK transforms:
// v' = Σ_j w_j · pose_j · bind_j⁻¹ · v.
std::vector<Vec3> skin(const SkinnedMesh& mesh, const HandPose& bind, const HandPose& pose) {
  std::vector<Vec3> out;
  out.reserve(mesh.vertexCount());
  for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
    const Vec3 p = mesh.positions[v].cast<double>();
    Vec3 acc = Vec3::Zero();
    double total = 0;
    for (std::size_t k = 0; k < 4; ++k) total += static_cast<double>(mesh.weights[v][k]);
    for (std::size_t k = 0; k < 4; ++k) {
      const double w = static_cast<double>(mesh.weights[v][k]) / total;
      if (w == 0) continue;
      const Transform& b = bind.bodies[mesh.joints[v][k]];
      const Transform& q = pose.bodies[mesh.joints[v][k]];
      acc += w * q.apply(b.rotation.transpose() * (p - b.translation));
    }
    out.push_back(acc);
  }
  return out;
}

// `orientation` holds the hand (and places the forearm behind it) as the
// exporters do (heldPoseOptions); the default is the citation form. With
// `moving`, the orientation and the root trajectory are that sequence's at
// each time instead.
json expectedFor(const HandModel& model, const std::vector<HandshapeControls>& controls,
                 const std::vector<double>& times, Side side, double scale, const SkinnedMesh* mesh,
                 const HandOrientation& orientation = {},
                 const HandshapeSequence* moving = nullptr) {
  const Mat3 a = palmToYUp();
  HandPose bind;
  poseFromControls(model, HandshapeControls{}, bind, nullptr, {.side = side});
  json bones = json::object(), tips = json::object(), vertices = json::array();
  for (std::size_t b = 0; b < kBodyCount; ++b) bones[std::string(kBodyNames[b])] = json::array();
  bones["forearm"] = json::array();
  for (const char* t : kTipNames) tips[t] = json::array();
  for (std::size_t k = 0; k < controls.size(); ++k) {
    const HandshapeControls& c = controls[k];
    HandPose pose;
    poseFromControls(model, c, pose, nullptr,
                     moving ? heldPoseOptions(model, side, sampleOrientation(*moving, times[k]),
                                              samplePosition(*moving, times[k]))
                            : heldPoseOptions(model, side, orientation));
    bones["forearm"].push_back(vec(a * pose.forearm.translation * scale));
    for (std::size_t b = 0; b < kBodyCount; ++b)
      bones[std::string(kBodyNames[b])].push_back(vec(a * pose.bodies[b].translation * scale));
    for (std::size_t t = 0; t < kTips.size(); ++t)
      tips[kTipNames[t]].push_back(vec(a * pose.landmarks[index(kTips[t])] * scale));
    if (mesh != nullptr) {
      json frame = json::array();
      for (const Vec3& p : skin(*mesh, bind, pose)) frame.push_back(vec(a * p * scale));
      vertices.push_back(std::move(frame));
    }
  }
  json out{{"side", name(side)}, {"times", times}, {"bones", bones}, {"tips", tips}};
  if (mesh != nullptr) out["vertices"] = std::move(vertices);
  return out;
}

bool write(const std::filesystem::path& path, const std::string& bytes) {
  if (Status s = writeFileAtomic(path.string(), bytes); !s) {
    std::cerr << s.error() << '\n';
    return false;
  }
  return true;
}

int run(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const HandModel& model = HandModel::standard();
  const SkinnedMesh boxes = boneBoxMesh(model);
  json files = json::array();
  bool ok = true;

  constexpr double kFps = 24;
  for (Side side : {Side::Right, Side::Left}) {
    const std::string s(name(side));
    // A static handshape, as GLB and as .gltf.
    const Handshape d = letterD(side);
    for (bool binary : {true, false}) {
      const std::string file = "d_" + s + (binary ? ".glb" : ".gltf");
      Result<GltfFile> g = gltfFromHandshape(model, d, &boxes, {.binary = binary});
      if (!g) {
        std::cerr << file << ": " << g.error() << '\n';
        return 1;
      }
      ok = write(dir / file, g.value().bytes) && ok;
      const SkinnedMesh bound = meshFor(boxes, side);
      json e = expectedFor(model, {d.controls}, {0.0}, side, 1e-3, &bound);
      e["file"] = file;
      e["kind"] = "gltf";
      e["animated"] = false;
      files.push_back(e);
    }
    // Held in an orientation with a bent wrist: the forearm node turns, the
    // palm's rotation is the wrist's.
    {
      Handshape held = d;
      held.orientation = makeOrientation(Vec3(1, 0, 1), Vec3::UnitY(),
                                         {.flexion = 40, .deviation = -15, .forearm_rotation = 60})
                             .value();
      const std::string file = "d_wrist_" + s + ".glb";
      Result<GltfFile> g = gltfFromHandshape(model, held, &boxes);
      if (!g) {
        std::cerr << file << ": " << g.error() << '\n';
        return 1;
      }
      ok = write(dir / file, g.value().bytes) && ok;
      const SkinnedMesh bound = meshFor(boxes, side);
      json e = expectedFor(model, {d.controls}, {0.0}, side, 1e-3, &bound, *held.orientation);
      e["file"] = file;
      e["kind"] = "gltf";
      e["animated"] = false;
      files.push_back(e);
    }
    // J, a movement (animation/letter_movements.h): the forearm's rotation
    // and translation animated (the root trajectory).
    {
      Handshape i = HandshapeLibrary::builtin().findId("i")->handshape;
      const HandshapeSequence j = letterMovement("j", i, side).value();
      // Checked at the 24 fps grid only (each one a sample of the file), so
      // that Blender evaluates whole frames; J's keys at 0.3 and 0.55 s are
      // off the grid.
      std::vector<double> times;
      for (double t : animationTimes(j, kFps))
        if (std::abs(t * kFps - std::round(t * kFps)) < 1e-9) times.push_back(t);
      std::vector<HandshapeControls> controls;
      for (double t : times) controls.push_back(sampleControls(model, j, t));
      const std::string file = "j_" + s + ".glb";
      Result<GltfFile> g = gltfFromSequence(model, j, &boxes, {.fps = kFps});
      if (!g) {
        std::cerr << file << ": " << g.error() << '\n';
        return 1;
      }
      ok = write(dir / file, g.value().bytes) && ok;
      const SkinnedMesh bound = meshFor(boxes, side);
      json e = expectedFor(model, controls, times, side, 1e-3, &bound, {}, &j);
      e["file"] = file;
      e["kind"] = "gltf";
      e["animated"] = true;
      e["tracks"] = 18;  // 17 rotations and the forearm's translation
      files.push_back(e);
    }
    // A sequence: LINEAR and STEP animations, and a skeleton without a mesh.
    for (Interpolation interpolation : {Interpolation::Smooth, Interpolation::Step}) {
      const HandshapeSequence seq = fingerspelling(side, interpolation);
      const bool step = interpolation == Interpolation::Step;
      std::vector<double> times;
      if (step) {
        for (const SequenceKey& k : seq.keys) times.push_back(k.time);
      } else {
        times = animationTimes(seq, kFps);
      }
      std::vector<HandshapeControls> controls;
      for (double t : times) controls.push_back(sampleControls(model, seq, t));
      const std::string file = "sequence_" + std::string(name(interpolation)) + "_" + s + ".glb";
      Result<GltfFile> g = gltfFromSequence(model, seq, &boxes, {.fps = kFps});
      if (!g) {
        std::cerr << file << ": " << g.error() << '\n';
        return 1;
      }
      ok = write(dir / file, g.value().bytes) && ok;
      const SkinnedMesh bound = meshFor(boxes, side);
      json e = expectedFor(model, controls, times, side, 1e-3, &bound);
      e["file"] = file;
      e["kind"] = "gltf";
      e["animated"] = true;
      files.push_back(e);

      if (!step) {
        const std::string bare = "skeleton_" + s + ".gltf";
        Result<GltfFile> k = gltfFromSequence(model, seq, nullptr, {.binary = false, .fps = kFps});
        if (!k) {
          std::cerr << bare << ": " << k.error() << '\n';
          return 1;
        }
        ok = write(dir / bare, k.value().bytes) && ok;
        json eb = expectedFor(model, controls, times, side, 1e-3, nullptr);
        eb["file"] = bare;
        eb["kind"] = "gltf";
        eb["animated"] = true;
        files.push_back(eb);

        // BVH: uniform frames i / fps (bvhFromSequence), centimetres.
        const std::string bvh = "sequence_" + s + ".bvh";
        ok = write(dir / bvh, bvhFromSequence(model, seq, kFps)) && ok;
        std::vector<double> frame_times;
        std::vector<HandshapeControls> frame_controls;
        const auto frames = static_cast<int>(std::ceil(seq.duration() * kFps - 1e-9)) + 1;
        for (int i = 0; i < frames; ++i) {
          frame_times.push_back(i / kFps);
          frame_controls.push_back(sampleControls(model, seq, i / kFps));
        }
        json ev = expectedFor(model, frame_controls, frame_times, side, 0.1, nullptr);
        ev["file"] = bvh;
        ev["kind"] = "bvh";
        ev["animated"] = true;
        files.push_back(ev);
      }
    }
  }
  if (!write(dir / "expected.json", json{{"files", files}}.dump(1))) return 1;
  return ok ? 0 : 1;
}

}  // namespace
}  // namespace handshape

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: export_fixtures OUTDIR\n";
    return 2;
  }
  return handshape::run(argv[1]);
}
