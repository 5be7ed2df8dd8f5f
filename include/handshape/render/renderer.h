#pragma once
// Offscreen OpenGL rendering of a skinned hand (docs/rendering.md,
// "Renderer"). EGL with Mesa's surfaceless platform, an OpenGL 3.3 core
// context and a multisampled framebuffer: no display, no window system. On a
// machine without a GPU Mesa renders with llvmpipe.
//
// One Renderer owns one GL context; it is not thread-safe. Create it once and
// render many images with it.

#include "handshape/core/result.h"
#include "handshape/mesh/hand_look.h"
#include "handshape/mesh/hand_mesh.h"
#include "handshape/render/camera.h"
#include "handshape/render/image.h"
#include "handshape/skinning/skinning.h"

#include <memory>
#include <span>

namespace handshape {

/// How the hand looks. Colours are sRGB, 0..1.
/// Defaults: the look every picture of the hand shares (mesh/hand_look.h).
struct RenderStyle {
  Eigen::Vector3f skin = color(look::kSkinSrgb);
  Eigen::Vector3f nail = color(look::kNailSrgb);
  /// A dark neutral grey gradient, as a studio backdrop: light skin stands
  /// out against it (MediaPipe detects 52 of the library's 71 handshapes on
  /// it against 43 on the former pale blue-grey, docs/mediapipe-check.md).
  Eigen::Vector3f background_top = color(look::kBackgroundTopSrgb);
  Eigen::Vector3f background_bottom = color(look::kBackgroundBottomSrgb);
  /// Multisampling (1 = off). 4 is smooth at 512 px.
  int samples = 4;

  static Eigen::Vector3f color(const look::Rgb& c) { return {c[0], c[1], c[2]}; }
};

class Renderer {
 public:
  /// Opens a surfaceless EGL display and an OpenGL 3.3 core context. Fails
  /// with a message when EGL or OpenGL is unavailable.
  static Result<std::unique_ptr<Renderer>> create();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads a mesh's triangles and per-vertex material (replacing the
  /// previous one). Vertices come per pose through draw().
  void setMesh(const HandMesh& mesh);

  /// Renders the skinned vertices of the current mesh (same count and order)
  /// seen by `camera`.
  Result<Image> draw(const SkinnedVertices& vertices, const Camera& camera,
                     const RenderStyle& style = {});

  /// "vendor / renderer / version" of the GL context, for reports.
  std::string description() const;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace handshape
