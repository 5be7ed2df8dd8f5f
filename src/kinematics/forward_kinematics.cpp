// Forward kinematics of the 16-body hand (McDonald et al. §3; model-spec §6).
//
// Finger i: the proximal phalanx's frame, in the palm frame, is
//   R = R_x(radiation + spread) · R_z(q_i + twist) · R_y(mcp_bend)
// i.e. the rest frame M_i = R_x(radiation) · R_z(q_i) with the spread taken
// about the radiated x (model-spec §4), then the twist about the finger's z,
// then the bend about the twisted y ("spread first, then bend", §3.1). PIP and
// DIP are hinges about the local y.
//
// Thumb: the CMC is a spherical joint centred in the metacarpal base (§3.2):
//   R = R_z(-θ) · R_x(-φ) · R_z(rest_twist + τ)
// so the metacarpal points along (sin θ sin φ, cos θ sin φ, cos φ): θ = 0 lies
// in the palm plane on the thumb side, θ = 90° points out of the palm, and φ
// tilts the thumb away from the palm's z. The opposition twist τ (0..45°) is
// a positive rotation about the thumb's distal-pointing z: it turns the pad
// (the thumb's +x, the side it flexes toward) toward the ulnar fingers, the
// pronation of opposition (§3.2). MCP and IP are hinges about the local y.

#include "handshape/kinematics/forward_kinematics.h"

#include "handshape/core/assert.h"

#include <cmath>

namespace handshape {
namespace {

// R · R_y(angle), touching only the two columns that change.
inline void postRotateY(Mat3& r, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const Vec3 x = r.col(0), z = r.col(2);
  r.col(0) = c * x - s * z;
  r.col(2) = s * x + c * z;
}

// R_x(a) · R_z(b) · R_y(c) in closed form.
inline Mat3 rotationXZY(double a, double b, double c) {
  const double ca = std::cos(a), sa = std::sin(a);
  const double cb = std::cos(b), sb = std::sin(b);
  const double cc = std::cos(c), sc = std::sin(c);
  Mat3 r;
  r << cb * cc, -sb, cb * sc,                                   //
      ca * sb * cc + sa * sc, ca * cb, ca * sb * sc - sa * cc,  //
      sa * sb * cc - ca * sc, sa * cb, sa * sb * sc + ca * cc;
  return r;
}

// R_z(a) · R_x(b) · R_z(c) in closed form.
inline Mat3 rotationZXZ(double a, double b, double c) {
  const double ca = std::cos(a), sa = std::sin(a);
  const double cb = std::cos(b), sb = std::sin(b);
  const double cc = std::cos(c), sc = std::sin(c);
  Mat3 r;
  r << ca * cc - sa * cb * sc, -ca * sc - sa * cb * cc, sa * sb,  //
      sa * cc + ca * cb * sc, -sa * sc + ca * cb * cc, -ca * sb,  //
      sb * sc, sb * cc, cb;
  return r;
}

void mirrorInPlace(HandPose& pose) {
  // Reflection S = diag(1, -1, 1). Positions map to S p; frames to S R S, which
  // stays a proper rotation (the mirrored body's y axis is flipped back so the
  // frame remains right-handed).
  for (Transform& t : pose.bodies) {
    t.translation.y() = -t.translation.y();
    t.rotation.row(1) *= -1.0;
    t.rotation.col(1) *= -1.0;
  }
  for (Vec3& p : pose.landmarks) p.y() = -p.y();
}

}  // namespace

void forwardKinematics(const HandModel& model, const JointAngles& angles, HandPose& out,
                       const PoseOptions& options) {
  static_assert(kBodyParents[0] == -1);
  out.bodies[index(Body::Palm)] = Transform::identity();
  out.landmarks[index(Landmark::Wrist)] = Vec3::Zero();

  // Thumb.
  {
    const ThumbGeometry& g = model.thumb();
    const ThumbJoints& j = angles.thumb;
    Transform& meta = out.bodies[index(Body::ThumbMetacarpal)];
    meta.rotation = rotationZXZ(-j.cmc_bend, -j.cmc_spread, g.rest_twist + j.cmc_twist);
    meta.translation = g.cmc_position;
    Transform& prox = out.bodies[index(Body::ThumbProximal)];
    prox.rotation = meta.rotation;
    postRotateY(prox.rotation, j.mcp);
    prox.translation = meta.translation + g.metacarpal_length * meta.rotation.col(2);
    Transform& dist = out.bodies[index(Body::ThumbDistal)];
    dist.rotation = prox.rotation;
    postRotateY(dist.rotation, j.ip);
    dist.translation = prox.translation + g.proximal_length * prox.rotation.col(2);
    out.landmarks[index(Landmark::ThumbCmc)] = meta.translation;
    out.landmarks[index(Landmark::ThumbMcp)] = prox.translation;
    out.landmarks[index(Landmark::ThumbIp)] = dist.translation;
    out.landmarks[index(Landmark::ThumbTip)] =
        dist.translation + g.distal_length * dist.rotation.col(2);
  }

  // Fingers.
  for (Finger f : kFingers) {
    const FingerGeometry& g = model.finger(f);
    const FingerJoints& j = angles.finger(f);
    const std::size_t b = index(proximalBody(f));
    HANDSHAPE_ASSERT(kBodyParents[b] == 0 && kBodyParents[b + 1] == static_cast<int>(b) &&
                         kBodyParents[b + 2] == static_cast<int>(b + 1),
                     "finger chains are stored parents first");
    Transform& prox = out.bodies[b];
    prox.rotation =
        rotationXZY(g.radiation + j.mcp_spread, g.convergence_twist + j.mcp_twist, j.mcp_bend);
    prox.translation = g.mcp_position;
    Transform& mid = out.bodies[b + 1];
    mid.rotation = prox.rotation;
    postRotateY(mid.rotation, j.pip);
    mid.translation = prox.translation + g.proximal_length * prox.rotation.col(2);
    Transform& dist = out.bodies[b + 2];
    dist.rotation = mid.rotation;
    postRotateY(dist.rotation, j.dip);
    dist.translation = mid.translation + g.middle_length * mid.rotation.col(2);
    const std::size_t l = index(mcpLandmark(f));
    out.landmarks[l] = prox.translation;
    out.landmarks[l + 1] = mid.translation;
    out.landmarks[l + 2] = dist.translation;
    out.landmarks[l + 3] = dist.translation + g.distal_length * dist.rotation.col(2);
  }

  if (options.side == Side::Left) mirrorInPlace(out);
  const Transform& root = options.root;
  const bool identity_root = root.translation.isZero(0.0) && root.rotation.isIdentity(0.0);
  if (!identity_root) {
    for (Transform& t : out.bodies) t = root * t;
    for (Vec3& p : out.landmarks) p = root.apply(p);
  }
}

void poseFromControls(const HandModel& model, const HandshapeControls& controls, HandPose& out,
                      ClampReport* report, const PoseOptions& options) {
  forwardKinematics(model, jointAngles(model, controls, report), out, options);
}

}  // namespace handshape
