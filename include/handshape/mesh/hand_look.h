#pragma once
// How the hand looks, stated once for every picture of it (docs/rendering.md,
// "Renderer"): the offscreen renderer's shader, the glTF export's material
// and vertex colours, and the studio's three.js view (which reads these
// numbers from the WebAssembly model, wasm/handshape_wasm.cpp). Plain
// constants, no GL: any module may include it.
//
// The lights are a studio rig fixed to the camera, in view space (x right,
// y up, z toward the viewer, as OpenGL's eye space), so the hand is lit the
// same way from every view. Colours of surfaces are sRGB; the lights' and
// the ambient's are linear radiance multipliers as the renderer's shader uses
// them (a renderer whose diffuse term divides by pi, like three.js's
// physically based one, multiplies them by pi).

#include <array>
#include <cmath>

namespace handshape::look {

using Rgb = std::array<float, 3>;
using Direction = std::array<float, 3>;

/// Skin and nail albedo, sRGB 0..1: a light skin tone; the nail plate a
/// paler pink over it, so that the back of a hand (nails) and its front
/// (pads) are told apart at a glance.
constexpr Rgb kSkinSrgb{0.80f, 0.58f, 0.47f};
constexpr Rgb kNailSrgb{0.88f, 0.66f, 0.62f};

/// A vertex's nail coverage (HandMesh's per-vertex nail value, 0..1) becomes
/// the nail material's share through smoothstep(lo, hi, coverage): the plate
/// keeps a crisp edge on a mesh whose coverage ramps over a grid cell.
constexpr float kNailEdgeLow = 0.2f;
constexpr float kNailEdgeHigh = 0.8f;

/// The backdrop, sRGB: a dark neutral grey gradient, top to bottom. Light
/// skin stands out against it (MediaPipe detects more library handshapes on
/// it than on a pale backdrop, docs/mediapipe-check.md).
constexpr Rgb kBackgroundTopSrgb{0.22f, 0.22f, 0.23f};
constexpr Rgb kBackgroundBottomSrgb{0.16f, 0.16f, 0.17f};

struct Light {
  Direction toward_light;  ///< view space, need not be unit length
  Rgb radiance;            ///< linear
};

/// Key : fill about 18 : 1 and a weak ambient, so the shading shows the
/// hand's form (creases between curled fingers, the palm's hollow) rather
/// than a flat, bright silhouette: a warm key from the upper left, a cool
/// fill from the right, a rim light from behind.
constexpr std::array<Light, 3> kLights{{
    {{-0.55f, 0.60f, 0.60f}, {1.00f * 2.53f, 0.95f * 2.53f, 0.88f * 2.53f}},
    {{0.75f, 0.05f, 0.45f}, {0.70f * 0.1375f, 0.80f * 0.1375f, 1.00f * 0.1375f}},
    {{0.15f, 0.55f, -0.80f}, {1.00f * 0.54f, 0.98f * 0.54f, 0.95f * 0.54f}},
}};

/// Sky/ground ambient: the albedo times mix(ground, sky, (1 + n·up) / 2)
/// times kAmbientStrength, with up the view's y. Linear.
constexpr Rgb kAmbientSky{0.36f, 0.38f, 0.44f};
constexpr Rgb kAmbientGround{0.20f, 0.16f, 0.13f};
constexpr float kAmbientStrength = 0.405f;

/// Highlights: Blinn-Phong exponents and strengths, skin then nail (the nail
/// plate is smoother and shinier).
constexpr float kSkinShininess = 22.0f, kNailShininess = 90.0f;
constexpr float kSkinSpecular = 0.10f, kNailSpecular = 0.22f;

/// sRGB to linear (IEC 61966-2-1).
inline float srgbToLinear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

/// smoothstep(kNailEdgeLow, kNailEdgeHigh, coverage): the nail's share of a
/// vertex's material.
inline float nailShare(float coverage) {
  const float t =
      std::fmin(std::fmax((coverage - kNailEdgeLow) / (kNailEdgeHigh - kNailEdgeLow), 0.0f), 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

}  // namespace handshape::look
