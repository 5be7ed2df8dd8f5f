#pragma once
// Cameras for looking at a hand (docs/rendering.md, "Cameras"). All views are
// set in the palm frame (x out of the palm, y toward the thumb, z toward the
// fingers) and aim at the middle of the hand, so every handshape of a hand
// size is framed the same way and images compare.

#include "handshape/core/math.h"
#include "handshape/core/result.h"
#include "handshape/kinematics/forward_kinematics.h"
#include "handshape/model/digits.h"
#include "handshape/model/hand_model.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <string_view>

namespace handshape {

enum class View {
  Signer,  ///< as a person you sign with sees the hand: palm toward you, fingers up, a little from
           ///< the thumb side and above
  Palm,    ///< straight at the palm, fingers up
  Back,    ///< straight at the back of the hand, fingers up
  Side,    ///< from the thumb side, fingers up, palm to the right of the image for a right hand
  Orbit,   ///< free: azimuth and elevation given
};
std::string_view name(View v);
Result<View> parseView(std::string_view text);

/// Where the camera is. Angles in degrees, about the hand's centre:
/// azimuth 0 = in front of the palm (+x), 90 = on the thumb side (+y);
/// elevation + = above (toward the fingers' side, +z). For a left hand the
/// azimuth is mirrored, so left and right images are mirror images.
struct ViewSettings {
  View view = View::Signer;
  double azimuth_deg = 0;    ///< used by Orbit
  double elevation_deg = 0;  ///< used by Orbit
  /// Vertical field of view, degrees. 25 at the default distance is a person
  /// about 70 cm away.
  double fov_deg = 25;
  /// Zoom: radius of the sphere around the hand's centre that fills the image
  /// height, as a fraction of hand length. At 1.05 the hand (wrist crease to
  /// middle fingertip) is about half the image height with the forearm below
  /// it, as hands are in photographs, and a thumb held straight out (L, Y)
  /// stays well inside the frame. MediaPipe detects 64 of the library's 71
  /// handshapes so framed against 52 at 0.72, where the hand filled ~70% of
  /// the height (docs/mediapipe-check.md).
  double frame_per_hl = 1.05;
  /// The point the camera aims at (the image's centre): this far along the
  /// middle finger's line from the wrist, as a fraction of hand length. Below
  /// the hand's middle (0.45), so more forearm shows below the wrist.
  double centre_per_hl = 0.38;
  /// Frame each pose on its own landmarks (centre and size of their bounding
  /// sphere, plus `fit_margin_per_hl`) instead of the fixed frame above, so
  /// that a fist fills the image as an open hand does. Off by default: one
  /// scale for every handshape compares better, and MediaPipe detects more
  /// hands in the fixed frame (docs/mediapipe-check.md).
  bool fit = false;
  double fit_margin_per_hl = 0.10;
};

/// The tighter frame for small pictures a person scans (chart cells, the
/// studio's thumbnails): 0.72 HL around 0.45 HL, the hand about 70% of the
/// image height. The default frame leaves room around the hand, as a
/// photograph does, for MediaPipe's palm detector.
inline constexpr ViewSettings kCloseUpView{.frame_per_hl = 0.72, .centre_per_hl = 0.45};

/// A pinhole camera: world (palm frame, mm) to image pixels.
struct Camera {
  int width = 512;
  int height = 512;
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();        ///< camera from world
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();  ///< clip from camera (OpenGL)
  Vec3 eye = Vec3::Zero();

  /// Pixel coordinates of a world point: x right, y down, (0, 0) at the
  /// top-left corner of the image, pixel centres at +0.5. z is the distance
  /// in front of the camera, mm.
  Vec3 project(const Vec3& world) const;
};

/// The camera for a view of a hand of `model`'s size and `side`, in the
/// fixed frame (settings.fit is ignored: there is no pose to fit).
Camera makeCamera(const HandModel& model, Side side, const ViewSettings& settings, int width,
                  int height);
/// The camera for a view of `pose`: fitted to its landmarks when settings.fit
/// is set, else the fixed frame.
Camera makeCamera(const HandModel& model, Side side, const ViewSettings& settings, int width,
                  int height, const HandPose& pose);

}  // namespace handshape
