// Contact sites and contact measures (docs/handshapes.md, "Contacts").

#include "handshape/library/contacts.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace handshape {
namespace {

constexpr std::array<std::string_view, 6> kSurfaceNames = {"any",    "pad",   "back",
                                                           "radial", "ulnar", "tip"};
// The fingertip stretch: the distal 40% of the distal axis and its end cap,
// where tip-to-tip and tip-to-pad contacts of O, F, D, E and the numbers land.
constexpr double kTipFrom = 0.6;

std::optional<Part> partByName(std::string_view text) {
  for (int i = 0; i < kPartCount; ++i)
    if (name(static_cast<Part>(i)) == text) return static_cast<Part>(i);
  return std::nullopt;
}

std::optional<Surface> surfaceByName(std::string_view text) {
  for (std::size_t i = 0; i < kSurfaceNames.size(); ++i)
    if (kSurfaceNames[i] == text) return static_cast<Surface>(i);
  return std::nullopt;
}

}  // namespace

std::string_view name(Surface s) { return kSurfaceNames[static_cast<std::size_t>(s)]; }

ContactSite defaultSite(Part part, Surface surface) {
  ContactSite s;
  s.part = part;
  s.surface = surface;
  s.from = surface == Surface::Tip ? kTipFrom : 0.0;
  s.to = 1.0;
  return s;
}

Result<ContactSite> parseContactSite(std::string_view text) {
  const std::string whole(text);
  // "<digit>.tip": the distal part's tip.
  if (text.ends_with(".tip")) {
    const std::string digit(text.substr(0, text.size() - 4));
    const std::optional<Part> distal = partByName(digit + ".distal");
    if (!distal) return Error{"unknown contact site '" + whole + "' (no digit '" + digit + "')"};
    return defaultSite(*distal, Surface::Tip);
  }
  // "<part>" or "<part>.<surface>", the part being "<digit>.<segment>" or "palm.<finger>".
  const std::size_t first = text.find('.');
  if (first == std::string_view::npos)
    return Error{"unknown contact site '" + whole +
                 "' (expected <digit>.<segment>[.<surface>] or <digit>.tip)"};
  const std::size_t second = text.find('.', first + 1);
  const std::string_view part_text =
      second == std::string_view::npos ? text : text.substr(0, second);
  const std::optional<Part> part = partByName(part_text);
  if (!part)
    return Error{"unknown contact site '" + whole + "' (no part '" + std::string(part_text) + "')"};
  if (second == std::string_view::npos) return defaultSite(*part, Surface::Any);
  const std::string_view surface_text = text.substr(second + 1);
  const std::optional<Surface> surface = surfaceByName(surface_text);
  if (!surface || *surface == Surface::Tip)
    return Error{"unknown contact site '" + whole + "' (surface '" + std::string(surface_text) +
                 "' is not one of any, pad, back, radial, ulnar; tips are <digit>.tip)"};
  return defaultSite(*part, *surface);
}

std::string siteName(const ContactSite& site) {
  if (site.surface == Surface::Tip) {
    const std::string_view part = name(site.part);
    return std::string(part.substr(0, part.find('.'))) + ".tip";
  }
  std::string out(name(site.part));
  if (site.surface != Surface::Any) out += "." + std::string(name(site.surface));
  return out;
}

Vec3 surfaceNormal(const HandPose& pose, Part part, Surface surface) {
  const Mat3& r = pose.bodies[index(body(part))].rotation;
  const bool thumb =
      part == Part::ThumbMetacarpal || part == Part::ThumbProximal || part == Part::ThumbDistal;
  // Fingers and palm: +y is toward the thumb (radial). The thumb's own y is
  // its flexion axis; with the thumb opposed (θ near 90) its +y faces the
  // little-finger side, so the thumb's radial side is -y (contacts.h).
  const Vec3 radial = thumb ? Vec3(-r.col(1)) : Vec3(r.col(1));
  switch (surface) {
    case Surface::Any:
      return Vec3::Zero();
    case Surface::Pad:
      return r.col(0);
    case Surface::Back:
      return -r.col(0);
    case Surface::Radial:
      return radial;
    case Surface::Ulnar:
      return -radial;
    case Surface::Tip:
      return (r.col(2) + r.col(0)).normalized();
  }
  return Vec3::Zero();
}

ContactMeasure measureContact(const HandPose& pose, const HandCapsules& capsules,
                              const Contact& contact, const ContactSettings& settings) {
  const Capsule& ca = capsules[contact.a.part];
  const Capsule& cb = capsules[contact.b.part];
  auto point = [](const Capsule& c, double t) { return Vec3(c.a + (c.b - c.a) * t); };
  const ClosestPoints cp = closestPoints(point(ca, contact.a.from), point(ca, contact.a.to),
                                         point(cb, contact.b.from), point(cb, contact.b.to));
  ContactMeasure m;
  m.point_a = cp.on_p;
  m.point_b = cp.on_q;
  m.gap_mm = cp.distance - ca.radius - cb.radius;
  m.gap_ok = m.gap_mm >= contact.minGap(settings) && m.gap_mm <= contact.maxGap(settings);
  // Angles between the contact line and each surface's outward normal. When
  // the axes meet the line is undefined; the overlap is reported anyway.
  auto angle = [&](const ContactSite& site, const Vec3& toward) {
    if (site.surface == Surface::Any || cp.distance < 1e-9) return 0.0;
    const Vec3 n = surfaceNormal(pose, site.part, site.surface);
    const double c = std::clamp(n.dot(toward) / cp.distance, -1.0, 1.0);
    return toDegrees(std::acos(c));
  };
  m.angle_a_deg = angle(contact.a, cp.on_q - cp.on_p);
  m.angle_b_deg = angle(contact.b, cp.on_p - cp.on_q);
  m.surfaces_ok =
      m.angle_a_deg <= settings.surface_cone_deg && m.angle_b_deg <= settings.surface_cone_deg;
  return m;
}

}  // namespace handshape
