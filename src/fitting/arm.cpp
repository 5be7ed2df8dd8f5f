// Orientation from the arm (docs/fitting.md, "Orientation from the arm").

#include "handshape/fitting/arm.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace handshape {

namespace {

// A left hand's palm frame is the right's mirrored through its x-z plane
// (docs/conventions.md, "Left hand"): a direction in it reads as the right
// hand's with y negated, and the forearm's frame mirrors the same way (S F S),
// so the right hand's formulas apply to mirrored vectors.
Vec3 rightPalm(const Vec3& v, Side side) {
  return side == Side::Left ? Vec3(v.x(), -v.y(), v.z()) : v;
}

double clampedAcosDeg(double c) { return std::acos(std::clamp(c, -1.0, 1.0)) / kDegToRad; }

}  // namespace

std::string_view name(SignerFrameSource s) {
  return s == SignerFrameSource::Shoulders ? "shoulders" : "camera";
}

Mat3 signerFromWorld(const ObservedArm& arm, Side side, SignerFrameSource* source) {
  // The camera's axes (MediaPipe's camera frame: x right, y down, z away).
  const Vec3 camera_up(0, -1, 0);
  Mat3 out;
  out.row(0) = Vec3(1, 0, 0).transpose();
  out.row(1) = camera_up.transpose();
  out.row(2) = Vec3(0, 0, -1).transpose();
  if (source != nullptr) *source = SignerFrameSource::Camera;
  if (!arm.shoulder.present() || !arm.other_shoulder.present()) return out;
  const Vec3 left = side == Side::Left ? arm.shoulder.position_mm : arm.other_shoulder.position_mm;
  const Vec3 right = side == Side::Left ? arm.other_shoulder.position_mm : arm.shoulder.position_mm;
  const Vec3 x_axis = left - right;
  if (!(x_axis.norm() > 1e-6) || !x_axis.allFinite()) return out;
  const Vec3 x = x_axis.normalized();
  const Vec3 y_raw = camera_up - camera_up.dot(x) * x;
  // Shoulders one above the other (a signer lying down): no usable frame.
  if (y_raw.norm() < 0.1) return out;
  const Vec3 y = y_raw.normalized();
  out.row(0) = x.transpose();
  out.row(1) = y.transpose();
  out.row(2) = x.cross(y).transpose();
  if (source != nullptr) *source = SignerFrameSource::Shoulders;
  return out;
}

WristAngles wristFromForearmAxis(const Vec3& u) {
  // forearmFromPalm(w)^T e_z = R_x(d) R_y(-f) e_z = (-sin f, -sin d cos f, cos d cos f).
  WristAngles w;
  w.flexion = std::atan2(-u.x(), std::hypot(u.y(), u.z())) / kDegToRad;
  w.deviation = std::atan2(-u.y(), u.z()) / kDegToRad;
  w.forearm_rotation = 0;
  return w;
}

std::optional<ArmFit> fitArm(const Transform& world_from_palm, Side side, const ObservedArm& arm,
                             const JointLimits& limits, const ArmFitOptions& options) {
  if (!arm.elbow.present() || !arm.elbow.position_mm.allFinite()) return std::nullopt;
  const Mat3& r = world_from_palm.rotation;
  const Vec3& wrist = world_from_palm.translation;
  auto inPalm = [&](const Vec3& world) { return rightPalm(r.transpose() * (world - wrist), side); };
  const Vec3 elbow = inPalm(arm.elbow.position_mm);
  if (!(elbow.norm() >= options.min_forearm_length_mm)) return std::nullopt;
  const Vec3 u = -elbow.normalized();  // the forearm's z: from the elbow toward the wrist

  ArmFit out;
  out.unclamped = wristFromForearmAxis(u);
  if (arm.shoulder.present() && arm.shoulder.position_mm.allFinite()) {
    const Vec3 upper = inPalm(arm.shoulder.position_mm) - elbow;  // elbow -> shoulder
    if (upper.norm() > 1e-6) {
      // 0 when the forearm continues the upper arm (shoulder -> elbow).
      out.elbow_bend_deg = clampedAcosDeg(u.dot(-upper.normalized()));
      if (*out.elbow_bend_deg >= options.min_elbow_bend_deg) {
        // The reference at zero rotation (docs/fitting.md, "Orientation
        // from the arm"): the forearm's y toward the shoulder side of the
        // forearm (the thumb up with the elbow bent, AAOS's neutral), x = y × z.
        const Vec3 y_ref = (upper - upper.dot(u) * u).normalized();
        const Vec3 x_ref = y_ref.cross(u);
        // The forearm's x in the palm frame is R_x(d) R_y(-f) R_z(p) e_x.
        const Mat3 b =
            Eigen::AngleAxisd(out.unclamped.deviation * kDegToRad, Vec3::UnitX())
                .toRotationMatrix() *
            Eigen::AngleAxisd(-out.unclamped.flexion * kDegToRad, Vec3::UnitY()).toRotationMatrix();
        const Vec3 v = b.transpose() * x_ref;
        out.unclamped.forearm_rotation = std::atan2(v.y(), v.x()) / kDegToRad;
        out.forearm_rotation_known = true;
      }
    }
  }
  out.wrist = clampWrist(limits, out.unclamped, &out.clamped);
  const Mat3 signer = signerFromWorld(arm, side, &out.signer_frame);
  out.orientation.fingers = (signer * r.col(2)).normalized();
  out.orientation.palm = (signer * r.col(0)).normalized();
  out.orientation.wrist = out.wrist;
  return out;
}

}  // namespace handshape
