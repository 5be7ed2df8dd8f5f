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
//   orientation 9: fingers x, y, z, palm x, y, z (the signer's space,
//             docs/conventions.md "Orientation"), wrist flexion, deviation,
//             forearm rotation (degrees, "Wrist and forearm")
//   placement 20: signer_from_palm quaternion w, x, y, z; forearm position
//             x, y, z (mm) and quaternion w, x, y, z in the palm frame (like
//             bodies); the wrist used (clamped) ×3; fingers ×3 and palm ×3
//             as made perpendicular (makeOrientation)
//   wrist clamps 3 × 3: wrist value index (0 flexion, 1 deviation, 2 forearm
//             rotation), asked, used

#include "handshape/controls/controls.h"
#include "handshape/controls/orientation.h"
#include "handshape/formats/handshape_json.h"
#include "handshape/formats/pose_json.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/library/collision.h"
#include "handshape/mesh/hand_look.h"
#include "handshape/model/hand_model.h"

#include <emscripten/emscripten.h>
#include <string>

namespace {

std::string& scratch() {
  static std::string s;
  return s;
}

// Orientation buffers <-> HandOrientation (no checks: makeOrientation does them).
handshape::Vec3 vec3(const double* v) { return {v[0], v[1], v[2]}; }
void put(double* out, const handshape::Vec3& v) {
  for (int k = 0; k < 3; ++k) out[k] = v[k];
}

void putOrientation(const handshape::HandOrientation& o, double* out) {
  put(out, o.fingers);
  put(out + 3, o.palm);
  out[6] = o.wrist.flexion;
  out[7] = o.wrist.deviation;
  out[8] = o.wrist.forearm_rotation;
}

void putQuaternion(const handshape::Mat3& r, double* out) {
  const handshape::QuaternionWxyz q = handshape::quaternionWxyz(r);
  out[0] = q.w;
  out[1] = q.x;
  out[2] = q.y;
  out[3] = q.z;
}

}  // namespace

extern "C" {

EMSCRIPTEN_KEEPALIVE int hs_control_count() { return handshape::kControlCount; }
EMSCRIPTEN_KEEPALIVE int hs_body_count() { return handshape::kBodyCount; }
EMSCRIPTEN_KEEPALIVE int hs_landmark_count() { return handshape::kLandmarkCount; }

/// The model as JSON (modelJson plus "controls": names, ranges, neutral values;
/// "wrist": the wrist's three ranges).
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
  // The wrist's ranges (JointLimits), in hs_orient's order: the page's
  // wrist sliders span them; beyond them hs_orient clamps.
  const JointLimits& l = model.limits();
  nlohmann::json wrist = nlohmann::json::array();
  for (const auto& [n, r] :
       {std::pair{"flexion", l.wrist_flexion}, std::pair{"deviation", l.wrist_deviation},
        std::pair{"forearm_rotation", l.forearm_rotation}})
    wrist.push_back({{"name", n}, {"min", r.min}, {"max", r.max}, {"neutral", 0.0}});
  j["wrist"] = std::move(wrist);
  scratch() = j.dump();
  return scratch().c_str();
}

/// How the hand looks (mesh/hand_look.h), for the page's three.js view: the
/// same skin, nails, backdrop and camera-fixed lights as the native renders.
/// Colours of surfaces sRGB; lights and ambient linear, as the native shader
/// uses them. The pointer stays valid until the next call that returns text.
EMSCRIPTEN_KEEPALIVE const char* hs_look_json() {
  using namespace handshape;
  auto rgb = [](const look::Rgb& c) { return nlohmann::json::array({c[0], c[1], c[2]}); };
  nlohmann::json lights = nlohmann::json::array();
  for (const look::Light& l : look::kLights)
    lights.push_back({{"toward_light", rgb(l.toward_light)}, {"radiance", rgb(l.radiance)}});
  const nlohmann::json j = {
      {"skin_srgb", rgb(look::kSkinSrgb)},
      {"nail_srgb", rgb(look::kNailSrgb)},
      {"nail_edges", {look::kNailEdgeLow, look::kNailEdgeHigh}},
      {"background_top_srgb", rgb(look::kBackgroundTopSrgb)},
      {"background_bottom_srgb", rgb(look::kBackgroundBottomSrgb)},
      {"lights", std::move(lights)},
      {"ambient",
       {{"sky", rgb(look::kAmbientSky)},
        {"ground", rgb(look::kAmbientGround)},
        {"strength", look::kAmbientStrength}}},
  };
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

/// The error of the last orientation call that failed (text valid until the
/// next call that returns text).
EMSCRIPTEN_KEEPALIVE const char* hs_last_error() { return scratch().c_str(); }

/// Places the hand as `handshape pose` does for a handshape/1 file with this
/// orientation (apps/handshape/commands.cpp, runPose): the wrist clamped to
/// the model's limits (clampWrist), the directions checked and made
/// perpendicular (makeOrientation), the forearm placed behind the palm by the
/// forward kinematics (HandPose::forearm, mirrored for a left hand). Returns
/// the number of clamped wrist values (rows in `clamps`), or -1 when the
/// directions are not an orientation (hs_last_error says why).
EMSCRIPTEN_KEEPALIVE int hs_orient(const double* orientation, int left, double* placement,
                                   double* clamps) {
  using namespace handshape;
  const HandModel& model = HandModel::standard();
  const WristAngles asked{orientation[6], orientation[7], orientation[8]};
  const WristAngles used = clampWrist(model.limits(), asked);
  Result<HandOrientation> o = makeOrientation(vec3(orientation), vec3(orientation + 3), used);
  if (!o) {
    scratch() = o.error();
    return -1;
  }
  // The forearm depends on the wrist alone (forward_kinematics.h, PoseOptions):
  // any handshape's pose has the same one.
  static const JointAngles neutral = jointAngles(model, HandshapeControls{});
  HandPose pose;
  forwardKinematics(model, neutral, pose,
                    {.side = left ? Side::Left : Side::Right, .wrist = o.value().wrist});
  putQuaternion(o.value().signerFromPalm(), placement);
  put(placement + 4, pose.forearm.translation);
  putQuaternion(pose.forearm.rotation, placement + 7);
  placement[11] = used.flexion;
  placement[12] = used.deviation;
  placement[13] = used.forearm_rotation;
  put(placement + 14, o.value().fingers);
  put(placement + 17, o.value().palm);
  const double a[3] = {asked.flexion, asked.deviation, asked.forearm_rotation};
  const double u[3] = {used.flexion, used.deviation, used.forearm_rotation};
  int n = 0;
  for (int k = 0; k < 3; ++k)
    if (a[k] != u[k]) {
      clamps[3 * n] = k;
      clamps[3 * n + 1] = a[k];
      clamps[3 * n + 2] = u[k];
      ++n;
    }
  return n;
}

/// Reads a handshape/1 "orientation" block (JSON text, parseOrientationJson:
/// named directions or vectors) into `orientation` (9 doubles, above).
/// Returns 0, or -1 with hs_last_error naming the field that is wrong.
EMSCRIPTEN_KEEPALIVE int hs_orientation_from_json(const char* text, double* orientation) {
  using namespace handshape;
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    scratch() = "orientation: not JSON";
    return -1;
  }
  Result<HandOrientation> o = parseOrientationJson(j);
  if (!o) {
    scratch() = o.error();
    return -1;
  }
  putOrientation(o.value(), orientation);
  return 0;
}

/// The handshape/1 "orientation" block of `orientation` (9 doubles) as JSON
/// text (toJson: directions by name when they are one of the 26 named), or
/// "" when the directions are not an orientation (hs_last_error says why).
/// The wrist is written as given, like the controls: clamping is the pose's.
EMSCRIPTEN_KEEPALIVE const char* hs_orientation_to_json(const double* orientation) {
  using namespace handshape;
  const WristAngles wrist{orientation[6], orientation[7], orientation[8]};
  Result<HandOrientation> o = makeOrientation(vec3(orientation), vec3(orientation + 3), wrist);
  if (!o) {
    scratch() = o.error();
    return "";
  }
  scratch() = toJson(o.value()).dump();
  return scratch().c_str();
}

/// The same orientation for the other hand (mirroredOrientation: the
/// signer's space mirrored left to right), `in` to `out` (9 doubles each).
EMSCRIPTEN_KEEPALIVE void hs_mirror_orientation(const double* in, double* out) {
  using namespace handshape;
  HandOrientation o;
  o.fingers = vec3(in);
  o.palm = vec3(in + 3);
  o.wrist = {in[6], in[7], in[8]};
  putOrientation(mirroredOrientation(o), out);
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
