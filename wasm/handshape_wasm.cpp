// The model compiled to WebAssembly for the studio page (docs/studio.md,
// "The model in the page"): the same sources as the native library, exposed
// through a small C ABI that writes into caller-provided buffers, so a slider
// move costs one call and no allocation.
//
// Buffers (doubles):
//   controls  16, in Control order (thumb.spread .. pinky.hook), degrees
//   bodies    16 × 7: position x, y, z (mm), quaternion w, x, y, z; by Body
//   landmarks 21 × 3 (mm), MediaPipe order
//   clamps    16 × 3: control index, asked, used (the first `count` rows)

#include "handshape/controls/controls.h"
#include "handshape/formats/pose_json.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/collision.h"
#include "handshape/model/hand_model.h"

#include <emscripten/emscripten.h>
#include <string>

namespace {

std::string& scratch() {
  static std::string s;
  return s;
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE int hs_control_count() { return handshape::kControlCount; }
EMSCRIPTEN_KEEPALIVE int hs_body_count() { return handshape::kBodyCount; }
EMSCRIPTEN_KEEPALIVE int hs_landmark_count() { return handshape::kLandmarkCount; }

/// The model as JSON (modelJson plus "controls": names, ranges, neutral values).
/// The pointer stays valid until the next call that returns text.
EMSCRIPTEN_KEEPALIVE const char* hs_model_json() {
  using namespace handshape;
  const HandModel& model = HandModel::standard();
  nlohmann::json j = modelJson(model);
  j["controls"] = controlSlidersJson(model);
  nlohmann::json bodies = nlohmann::json::array();
  for (std::string_view b : kBodyNames) bodies.push_back(b);
  j["body_names"] = std::move(bodies);
  nlohmann::json parents = nlohmann::json::array();
  for (int p : kBodyParents) parents.push_back(p);
  j["body_parents"] = std::move(parents);
  // The page's capsule stand-in: body b (1..15) is Part b-1 (collision.h),
  // the collision capsules' own radii; the palm (body 0) is drawn as a slab.
  nlohmann::json radii = nlohmann::json::array({nullptr});
  const std::array<double, kPartCount> part = partRadii(model);
  for (int b = 1; b < kBodyCount; ++b) radii.push_back(part[static_cast<std::size_t>(b - 1)]);
  j["capsule_radii"] = std::move(radii);
  scratch() = j.dump();
  return scratch().c_str();
}

/// Poses the controls; returns the number of clamped controls.
EMSCRIPTEN_KEEPALIVE int hs_pose(const double* controls, int left, double* bodies,
                                 double* landmarks, double* clamps) {
  using namespace handshape;
  HandshapeControls c;
  for (int i = 0; i < kControlCount; ++i) set(c, static_cast<Control>(i), controls[i]);
  ClampReport report;
  HandPose pose;
  poseFromControls(HandModel::standard(), c, pose, &report,
                   {.side = left ? Side::Left : Side::Right});
  for (int b = 0; b < kBodyCount; ++b) {
    const Transform& t = pose.bodies[static_cast<std::size_t>(b)];
    const QuaternionWxyz q = quaternionWxyz(t.rotation);
    double* o = bodies + 7 * b;
    o[0] = t.translation.x();
    o[1] = t.translation.y();
    o[2] = t.translation.z();
    o[3] = q.w;
    o[4] = q.x;
    o[5] = q.y;
    o[6] = q.z;
  }
  for (int l = 0; l < kLandmarkCount; ++l) {
    const Vec3& p = pose.landmarks[static_cast<std::size_t>(l)];
    for (int k = 0; k < 3; ++k) landmarks[3 * l + k] = p[k];
  }
  int n = 0;
  for (const ClampedControl& cc : report) {
    clamps[3 * n] = static_cast<int>(cc.control);
    clamps[3 * n + 1] = cc.asked;
    clamps[3 * n + 2] = cc.used;
    ++n;
  }
  return n;
}

}  // extern "C"

// ---- the notation panel (docs/notation.md, "In the studio") ----------------
// The notation of the hand on screen, computed by the same notate() as the
// CLI's `handshape notate` and the lexicon's stored notation.

#include "handshape/notation/notation.h"

extern "C" {

/// The handshape-notation/1 JSON of 16 controls (Control order, degrees;
/// clamped as posing does). The pointer stays valid until the next call that
/// returns text.
EMSCRIPTEN_KEEPALIVE const char* hs_notate(const double* controls) {
  using namespace handshape;
  HandshapeControls c;
  for (int i = 0; i < kControlCount; ++i) set(c, static_cast<Control>(i), controls[i]);
  scratch() = toJson(notate(HandModel::standard(), c)).dump();
  return scratch().c_str();
}

}  // extern "C"
