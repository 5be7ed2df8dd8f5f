#pragma once
// The maths vocabulary shared by every module. Conventions (docs/conventions.md):
// column vectors, right-handed frames, a rotation matrix's columns are the
// rotated frame's axes expressed in the parent frame, millimetres, and radians
// inside the code (degrees only at interfaces a person or a file sees).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <numbers>

namespace handshape {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;  // Eigen stores (x, y, z, w); print with quaternionWxyz().

inline constexpr double kDegToRad = std::numbers::pi / 180.0;
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

constexpr double toRadians(double degrees) { return degrees * kDegToRad; }
constexpr double toDegrees(double radians) { return radians * kRadToDeg; }

/// A rigid transform: maps a point p in the child frame to rotation * p + translation
/// in the parent frame.
struct Transform {
  Mat3 rotation = Mat3::Identity();
  Vec3 translation = Vec3::Zero();

  static Transform identity() { return {}; }
  Vec3 apply(const Vec3& point) const { return rotation * point + translation; }
  Transform operator*(const Transform& child) const {
    return {rotation * child.rotation, rotation * child.translation + translation};
  }
};

/// Elementary rotations about the frame's own axes (positive = right-hand rule).
Mat3 rotationX(double radians);
Mat3 rotationY(double radians);
Mat3 rotationZ(double radians);

/// A quaternion in the order [w, x, y, z], the order every file and JSON
/// output of this project uses. Named so the order is never a silent guess.
struct QuaternionWxyz {
  double w, x, y, z;
};
QuaternionWxyz quaternionWxyz(const Mat3& rotation);

}  // namespace handshape
