#pragma once
// Synthetic landmark data for the fitter's tests and benchmarks: a handshape
// posed on the model, scaled, rotated and moved at random, with optional
// Gaussian noise. Seeded, so every run sees the same data.

#include "handshape/controls/controls.h"
#include "handshape/fitting/fitter.h"
#include "handshape/fitting/nearest_handshape.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/handshape_library.h"

#include <Eigen/Geometry>

#include "support/random_controls.h"
#include <array>
#include <random>
#include <string>
#include <vector>

namespace handshape::testing {

/// A ground-truth hand: controls, pose and size, and its landmarks.
struct SyntheticHand {
  HandshapeControls controls;
  Transform root;
  double scale = 1;
  Side side = Side::Right;
  std::array<Vec3, kLandmarkCount> landmarks;  ///< world, mm, noise-free
};

/// Recomputes h's world landmarks from its controls, root and scale.
inline void updateLandmarks(const HandModel& model, SyntheticHand& h) {
  HandFit truth;
  truth.controls = h.controls;
  truth.root = h.root;
  truth.scale = h.scale;
  h.landmarks = truth.landmarks(model, h.side);
}

/// Three draws of `d` as a vector, drawn z, y, x. The order is explicit
/// because a function's arguments are evaluated in an unspecified order
/// (`Vec3(d(rng), d(rng), d(rng))` is drawn z first by GCC and x first by
/// clang, so the two compilers tested other hands); z first keeps the hands
/// the tests were written with (GCC's).
template <class Distribution>
Vec3 drawVec3(Distribution& d, std::mt19937& rng) {
  const double z = d(rng);
  const double y = d(rng);
  const double x = d(rng);
  return Vec3(x, y, z);
}

inline Mat3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 zyx = drawVec3(n, rng);  // drawn before w, as GCC did (drawVec3)
  const double w = n(rng);
  Quat q(w, zyx.x(), zyx.y(), zyx.z());
  return q.normalized().toRotationMatrix();
}

/// Random hand pose: any orientation, palm origin within ±300 mm, hand length
/// uniform in [160, 215] mm (about the ANSUR II P5..P95 span of both sexes).
inline SyntheticHand syntheticHand(const HandModel& model, const HandshapeControls& controls,
                                   std::mt19937& rng, Side side = Side::Right) {
  std::uniform_real_distribution<double> pos(-300.0, 300.0);
  std::uniform_real_distribution<double> length(160.0, 215.0);
  SyntheticHand h;
  h.controls = controls;
  h.root = {randomRotation(rng), drawVec3(pos, rng)};
  h.scale = length(rng) / model.handLength();
  h.side = side;
  updateLandmarks(model, h);
  return h;
}

/// Observations of a hand with isotropic Gaussian noise of `sigma_mm` per axis.
inline ObservedLandmarks observe(const SyntheticHand& h, double sigma_mm, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  ObservedLandmarks o = ObservedLandmarks::allPresent(h.landmarks);
  if (sigma_mm > 0)
    for (Vec3& p : o.positions_mm) p += sigma_mm * drawVec3(n, rng);
  return o;
}

/// (1 - u) from + u to, control by control.
inline HandshapeControls blend(const HandshapeControls& from, const HandshapeControls& to,
                               double u) {
  HandshapeControls out;
  for (int c = 0; c < kControlCount; ++c) {
    const auto id = static_cast<Control>(c);
    set(out, id, (1 - u) * get(from, id) + u * get(to, id));
  }
  return out;
}

/// A fingerspelling-like sequence of true hands: each of `shapes` morphs
/// into the next over `frames_per_shape` frames (controls blended linearly;
/// 8 frames is a letter every 0.32 s at 25 fps) while the hand turns 0.02 rad
/// and moves 1.9 mm per frame. At most `count` frames.
inline std::vector<SyntheticHand> morphingHands(const HandModel& model,
                                                const std::vector<NamedHandshape>& shapes,
                                                std::size_t count, std::mt19937& rng,
                                                int frames_per_shape = 8) {
  std::vector<SyntheticHand> hands;
  SyntheticHand h = syntheticHand(model, shapes.front().controls, rng);
  for (std::size_t s = 0; s + 1 < shapes.size() && hands.size() < count; ++s)
    for (int i = 0; i < frames_per_shape && hands.size() < count; ++i) {
      h.controls = blend(shapes[s].controls, shapes[s + 1].controls,
                         i / static_cast<double>(frames_per_shape));
      h.root.rotation = h.root.rotation *
                        Eigen::AngleAxisd(0.02, Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
      h.root.translation += Vec3(1.5, -1.0, 0.5);
      updateLandmarks(model, h);
      hands.push_back(h);
    }
  return hands;
}

/// Every distinct handshape of the built-in library (data/handshapes), named
/// by its entry's id, in the library's order (alphabet, numbers,
/// phonological). Entries that share another's handshape (J = I + movement)
/// are left out: they are the same controls under a second name.
inline std::vector<NamedHandshape> libraryHandshapes() {
  std::vector<NamedHandshape> shapes;
  for (const LibraryEntry& e : HandshapeLibrary::builtin().entries())
    if (e.same_handshape_as.empty()) shapes.push_back({e.id, e.handshape.controls});
  return shapes;
}

}  // namespace handshape::testing
