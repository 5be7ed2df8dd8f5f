// Capsules of the posed hand and their overlaps (docs/handshapes.md).

#include "handshape/library/collision.h"

#include "handshape/core/assert.h"

#include <algorithm>
#include <cmath>

namespace handshape {
namespace {

constexpr std::array<std::string_view, kPartCount> kPartNames = {
    "thumb.metacarpal", "thumb.proximal",  "thumb.distal",   "index.proximal", "index.middle",
    "index.distal",     "middle.proximal", "middle.middle",  "middle.distal",  "ring.proximal",
    "ring.middle",      "ring.distal",     "pinky.proximal", "pinky.middle",   "pinky.distal",
    "palm.index",       "palm.middle",     "palm.ring",      "palm.pinky",
};

// Whether two bodies are the same or joined by one joint.
bool adjacentBodies(Body a, Body b) {
  const int ia = static_cast<int>(a), ib = static_cast<int>(b);
  return ia == ib || kBodyParents[index(a)] == ib || kBodyParents[index(b)] == ia;
}

std::vector<PartPair> buildPairs() {
  std::vector<PartPair> pairs;
  for (int i = 0; i < kPartCount; ++i)
    for (int j = i + 1; j < kPartCount; ++j) {
      const auto a = static_cast<Part>(i), b = static_cast<Part>(j);
      if (!adjacentBodies(body(a), body(b))) pairs.push_back({a, b});
    }
  return pairs;
}

}  // namespace

std::string_view name(Part p) { return kPartNames[index(p)]; }

Body body(Part p) {
  const int i = static_cast<int>(p);
  // Parts 0..14 are bodies 1..15 in the same order (digits.h); 15..18 the palm.
  return i < 15 ? static_cast<Body>(i + 1) : Body::Palm;
}

std::array<double, kPartCount> partRadii(const HandModel& model, const CapsuleSettings& settings) {
  const double HB = model.handBreadth();
  std::array<double, kPartCount> r{};
  r[index(Part::ThumbMetacarpal)] = settings.thumb_metacarpal_radius_per_hb * HB;
  r[index(Part::ThumbProximal)] = settings.thumb_proximal_radius_per_hb * HB;
  r[index(Part::ThumbDistal)] = settings.thumb_distal_radius_per_hb * HB;
  for (Finger f : kFingers) {
    const FingerGeometry& g = model.finger(f);
    const std::size_t p = index(proximalPart(f));
    r[p] = settings.proximal_radius_per_pip_width * g.width_pip;
    r[p + 1] = settings.middle_radius_per_dip_width * g.width_dip;
    r[p + 2] = settings.distal_radius_per_dip_width * g.width_dip;
    r[index(palmPart(f))] = settings.palm_radius_per_pip_width * g.width_pip;
  }
  return r;
}

HandCapsules handCapsules(const HandModel& model, const HandPose& pose,
                          const CapsuleSettings& settings) {
  const auto& L = pose.landmarks;
  const double HB = model.handBreadth(), HL = model.handLength();
  const std::array<double, kPartCount> radii = partRadii(model, settings);
  HandCapsules out;
  auto distal = [](const Vec3& joint, const Vec3& tip, double radius) {
    // Stop the axis one radius short of the tip so the surface reaches it.
    const Vec3 d = tip - joint;
    const double length = d.norm();
    const double keep = std::max(0.0, length - radius);
    return Capsule{joint, joint + (length > 0 ? d * (keep / length) : d), radius};
  };
  auto at = [&](Landmark l) { return L[index(l)]; };
  const auto part = [&](Part p) { return radii[index(p)]; };
  out.parts[index(Part::ThumbMetacarpal)] = {at(Landmark::ThumbCmc), at(Landmark::ThumbMcp),
                                             part(Part::ThumbMetacarpal)};
  out.parts[index(Part::ThumbProximal)] = {at(Landmark::ThumbMcp), at(Landmark::ThumbIp),
                                           part(Part::ThumbProximal)};
  out.parts[index(Part::ThumbDistal)] =
      distal(at(Landmark::ThumbIp), at(Landmark::ThumbTip), part(Part::ThumbDistal));
  for (Finger f : kFingers) {
    const std::size_t l = index(mcpLandmark(f));
    const std::size_t p = index(proximalPart(f));
    out.parts[p] = {L[l], L[l + 1], radii[p]};
    out.parts[p + 1] = {L[l + 1], L[l + 2], radii[p + 1]};
    out.parts[p + 2] = distal(L[l + 2], L[l + 3], radii[p + 2]);
    const Vec3 cmc(0.0, settings.palm_cmc_y_per_hb[index(f)] * HB, settings.palm_cmc_z_per_hl * HL);
    out.parts[index(palmPart(f))] = {pose.bodies[index(Body::Palm)].apply(cmc), L[l],
                                     part(palmPart(f))};
  }
  return out;
}

HandCapsules handCapsules(const HandModel& model, const HandshapeControls& controls,
                          const CapsuleSettings& settings) {
  HandPose pose;
  poseFromControls(model, controls, pose);
  return handCapsules(model, pose, settings);
}

ClosestPoints closestPoints(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
  // Ericson §5.1.9, with the degenerate (point) cases handled first.
  constexpr double kEps = 1e-12;
  const Vec3 d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a <= kEps && e <= kEps) {
    s = t = 0;
  } else if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  ClosestPoints out;
  out.s = s;
  out.t = t;
  out.on_p = p0 + d1 * s;
  out.on_q = q0 + d2 * t;
  out.distance = (out.on_p - out.on_q).norm();
  return out;
}

std::span<const PartPair> collisionPairs() {
  static const std::vector<PartPair> pairs = buildPairs();
  return pairs;
}

double surfaceGap(const HandCapsules& capsules, Part a, Part b) {
  const Capsule& ca = capsules[a];
  const Capsule& cb = capsules[b];
  return closestPoints(ca.a, ca.b, cb.a, cb.b).distance - ca.radius - cb.radius;
}

std::vector<Collision> overlaps(const HandCapsules& capsules) {
  std::vector<Collision> out;
  for (const PartPair& pair : collisionPairs()) {
    const Capsule& ca = capsules[pair.a];
    const Capsule& cb = capsules[pair.b];
    const ClosestPoints cp = closestPoints(ca.a, ca.b, cb.a, cb.b);
    const double depth = ca.radius + cb.radius - cp.distance;
    if (depth > 0) out.push_back({pair.a, pair.b, depth, cp.on_p, cp.on_q});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Collision& x, const Collision& y) { return x.depth_mm > y.depth_mm; });
  return out;
}

}  // namespace handshape
