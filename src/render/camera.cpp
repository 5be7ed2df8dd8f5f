// Cameras (see camera.h and docs/rendering.md, "Cameras").

#include "handshape/render/camera.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace handshape {
namespace {

struct Angles {
  double azimuth, elevation;
};

// Azimuth toward the thumb side, elevation toward the fingers' side, degrees.
Angles viewAngles(const ViewSettings& s) {
  switch (s.view) {
    // Someone you sign with sees the palm a little off its normal (hands are
    // rarely held square to the addressee) and from a little above (they look
    // slightly down at a hand held at chest height). 10 and 10 rather than
    // 20 and 12: MediaPipe detected 43 of the library's 71 handshapes against
    // 39 (docs/mediapipe-check.md).
    case View::Signer:
      return {10, 10};
    case View::Palm:
      return {0, 0};
    case View::Back:
      return {180, 0};
    case View::Side:
      return {90, 0};
    case View::Orbit:
      return {s.azimuth_deg, s.elevation_deg};
  }
  return {0, 0};
}

Eigen::Matrix4d lookAt(const Vec3& eye, const Vec3& target, const Vec3& up_hint) {
  const Vec3 f = (target - eye).normalized();
  Vec3 r = f.cross(up_hint);
  if (r.norm() < 1e-6) r = f.cross(Vec3::UnitX());
  r.normalize();
  const Vec3 u = r.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = r.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -r.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d perspective(double fov_y, double aspect, double near, double far) {
  const double t = 1.0 / std::tan(0.5 * fov_y);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  p(0, 0) = t / aspect;
  p(1, 1) = t;
  p(2, 2) = (far + near) / (near - far);
  p(2, 3) = 2 * far * near / (near - far);
  p(3, 2) = -1;
  return p;
}

}  // namespace

std::string_view name(View v) {
  switch (v) {
    case View::Signer:
      return "signer";
    case View::Palm:
      return "palm";
    case View::Back:
      return "back";
    case View::Side:
      return "side";
    case View::Orbit:
      return "orbit";
  }
  return "?";
}

Result<View> parseView(std::string_view text) {
  for (View v : {View::Signer, View::Palm, View::Back, View::Side, View::Orbit})
    if (name(v) == text) return v;
  return Error{"unknown view '" + std::string(text) + "' (signer, palm, back, side, orbit)"};
}

Vec3 Camera::project(const Vec3& world) const {
  const Eigen::Vector4d c = view * world.homogeneous();
  const Eigen::Vector4d clip = projection * c;
  const double x = clip.x() / clip.w(), y = clip.y() / clip.w();
  return {0.5 * (x + 1) * width, 0.5 * (1 - y) * height, -c.z()};
}

namespace {

Camera cameraAt(const Vec3& target, double radius, Side side, const ViewSettings& s, int width,
                int height) {
  const double mirror = side == Side::Left ? -1.0 : 1.0;
  const Angles a = viewAngles(s);
  const double az = toRadians(a.azimuth * mirror), el = toRadians(a.elevation);
  const Vec3 dir(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  const double fov = toRadians(s.fov_deg);
  const double distance = radius / std::tan(0.5 * fov);
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.eye = target + distance * dir;
  const Vec3 up =
      std::abs(a.elevation) > 85 ? Vec3(-dir.x(), -dir.y(), 0).normalized() : Vec3::UnitZ();
  cam.view = lookAt(cam.eye, target, up);
  const double near = std::max(10.0, distance - 3 * radius);
  cam.projection =
      perspective(fov, static_cast<double>(width) / height, near, distance + 3 * radius);
  return cam;
}

}  // namespace

Camera makeCamera(const HandModel& model, Side side, const ViewSettings& s, int width, int height) {
  const double HL = model.handLength();
  // On the middle finger's line across (a thumb held out reaches as far from
  // it as the fingertips do), below the knuckle line along the fingers.
  return cameraAt(Vec3(0, 0, s.centre_per_hl * HL), s.frame_per_hl * HL, side, s, width, height);
}

Camera makeCamera(const HandModel& model, Side side, const ViewSettings& s, int width, int height,
                  const HandPose& pose) {
  if (!s.fit) return makeCamera(model, side, s, width, height);
  // Bounding sphere of the landmarks: centre of their box, radius to the
  // farthest, plus a margin for the flesh around the joints and the tips.
  Vec3 lo = pose.landmarks[0], hi = pose.landmarks[0];
  for (const Vec3& p : pose.landmarks) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 centre = 0.5 * (lo + hi);
  double radius = 0;
  for (const Vec3& p : pose.landmarks) radius = std::max(radius, (p - centre).norm());
  return cameraAt(centre, radius + s.fit_margin_per_hl * model.handLength(), side, s, width,
                  height);
}

}  // namespace handshape
