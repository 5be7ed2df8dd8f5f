// Batched landmarks over many poses, single precision (docs/performance.md).
//
// The same model as forwardKinematics (forward_kinematics.cpp) and the same
// correlations as jointAngles (controls.cpp), arranged for throughput:
// - Poses go through in blocks of kBlock, stored as structure of arrays (one
//   array of kBlock floats per control and per output coordinate), so that
//   the computation is one loop over the poses of a block per digit, which
//   GCC vectorises (every helper inline, no branches, no library calls).
// - Controls are clamped in double exactly as jointAngles clamps them, then
//   rounded to float, and transposed into the block; the block's results are
//   transposed back to the caller's [pose][landmark][xyz]. Both transposes
//   use 4 × 4 shuffles in GCC's portable vector extension, which the
//   vectoriser would not find on its own.
// - Only positions are needed, and after the MCP (finger) or the CMC (thumb)
//   each chain stays in one plane of its base frame: the bones point along
//   (sin β, 0, cos β) with β the running sum of the hinge angles. So a finger
//   needs two columns of R_x(radiation + spread) · R_z(q + twist) and the
//   sines and cosines of the three running sums, and no matrix products.
// - Sines and cosines come from the float kernel of sincos.h (0.79 ulp):
//   25 per pose.
//
// Accuracy against the double path: see kBatchFloatMm in
// tests/support/tolerances.h (a few 1e-4 mm at worst by estimate, 3.3e-5 mm
// measured; the test allows 1e-3 mm).

#include "handshape/controls/correlations.h"
#include "handshape/core/assert.h"
#include "handshape/kinematics/forward_kinematics.h"

#include "sincos.h"
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

// Everything the block loop calls is forced inline: into the loop, so that
// it vectorises, and into each target clone below, so that it is compiled
// for that clone's instruction set.
#define HANDSHAPE_BATCH_INLINE [[gnu::always_inline]] inline

// The block loop is compiled for three x86-64 levels (AVX-512, AVX2 + FMA,
// and the SSE2 baseline), and the dynamic loader picks the best one for the
// CPU at start-up (GCC function multiversioning through an ifunc). Flags
// for the whole file (-mavx2 ...) would instead make the library crash on
// older CPUs. Elsewhere: the baseline only. src/CMakeLists.txt compiles
// this file with -ffp-contract=off, so the clones with FMA round exactly as
// the baseline does: the same floats on every x86-64 CPU.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define HANDSHAPE_BATCH_TARGETS \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define HANDSHAPE_BATCH_TARGETS
#endif

namespace handshape {
namespace {

// Poses per block: a multiple of every vector width in floats (4 for SSE2,
// 8 for AVX2, 16 for AVX-512).
constexpr std::size_t kBlock = 16;
constexpr std::size_t kCoordinates = 3 * kLandmarkCount;  // 63 floats per pose
constexpr float kDegToRadF = static_cast<float>(kDegToRad);

// Everything the block loop needs from the model, as floats, computed once
// per call.
struct BatchConstants {
  // Control ranges, degrees, in Control order (clamping happens in double).
  std::array<double, kControlCount> lo{}, hi{};
  // Finger correlations.
  float twist_per_degree_positive = 0, twist_per_degree_negative = 0;
  float mcp_min = 0, mcp_max = 0, pip_max = 0, dip_min = 0, dip_max = 0;
  float dip_per_pip = 0;
  // Thumb correlation: twist = twist_min + twist_span · spread_factor · bend_factor.
  float twist_onset = 0, twist_inverse_span = 0, twist_min = 0, twist_span = 0;
  float inverse_full_bend = 0;
  // Geometry.
  struct Finger {
    float radiation = 0, convergence = 0;
    float mcp[3] = {};
    float length[3] = {};
  };
  std::array<Finger, kFingerCount> fingers{};
  float cmc[3] = {};
  float rest_twist = 0;
  float thumb_length[3] = {};
};

BatchConstants batchConstants(const HandModel& model) {
  BatchConstants k;
  const JointLimits& limits = model.limits();
  for (int i = 0; i < kControlCount; ++i) {
    const RangeDeg r = controlRange(limits, static_cast<Control>(i));
    k.lo[static_cast<std::size_t>(i)] = r.min;
    k.hi[static_cast<std::size_t>(i)] = r.max;
  }
  auto f = [](double v) { return static_cast<float>(v); };
  const SpreadTwistRates rates = spreadTwistRates(limits);
  k.twist_per_degree_positive = f(rates.positive);
  k.twist_per_degree_negative = f(rates.negative);
  k.mcp_min = f(limits.finger_mcp_bend.min);
  k.mcp_max = f(limits.finger_mcp_bend.max);
  k.pip_max = f(limits.finger_pip.max);
  k.dip_min = f(limits.finger_dip.min);
  k.dip_max = f(limits.finger_dip.max);
  k.dip_per_pip = f(kDipPerPip);
  const RangeDeg& phi = limits.thumb_cmc_spread;
  const double onset = thumbTwistOnsetDeg(limits);
  k.twist_onset = f(onset);
  k.twist_inverse_span = f(1.0 / (phi.max - onset));
  k.twist_min = f(limits.thumb_cmc_twist.min);
  k.twist_span = f(limits.thumb_cmc_twist.span());
  k.inverse_full_bend = f(1.0 / kThumbTwistFullBendDeg);
  for (Finger finger : kFingers) {
    const FingerGeometry& g = model.finger(finger);
    BatchConstants::Finger& out = k.fingers[index(finger)];
    out.radiation = f(g.radiation);
    out.convergence = f(g.convergence_twist);
    for (int i = 0; i < 3; ++i) out.mcp[i] = f(g.mcp_position[i]);
    out.length[0] = f(g.proximal_length);
    out.length[1] = f(g.middle_length);
    out.length[2] = f(g.distal_length);
  }
  const ThumbGeometry& t = model.thumb();
  for (int i = 0; i < 3; ++i) k.cmc[i] = f(t.cmc_position[i]);
  k.rest_twist = f(t.rest_twist);
  k.thumb_length[0] = f(t.metacarpal_length);
  k.thumb_length[1] = f(t.proximal_length);
  k.thumb_length[2] = f(t.distal_length);
  return k;
}

// Output rows padded to a whole number of 4-float groups for the transpose.
constexpr std::size_t kOutRows = (kCoordinates + 3) / 4 * 4;

// A block in structure-of-arrays form.
struct Block {
  alignas(64) float control[kControlCount][kBlock];  // clamped, degrees
  alignas(64) float out[kOutRows][kBlock];           // landmark coordinates, mm
};

// Four floats as one GCC vector (SSE register on x86, NEON on ARM): for the
// transposes between the block's layout and the callers' layouts, which the
// vectoriser does not do on its own.
using Float4 = float __attribute__((vector_size(16)));
using Double4 = double __attribute__((vector_size(32)));  // two SSE2 registers, or one AVX

HANDSHAPE_BATCH_INLINE Float4 load4(const float* p) {
  Float4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
HANDSHAPE_BATCH_INLINE void store4(float* p, Float4 v) { std::memcpy(p, &v, sizeof v); }

// Transposes the 4 × 4 matrix whose rows are a, b, c, d.
HANDSHAPE_BATCH_INLINE void transpose4(Float4& a, Float4& b, Float4& c, Float4& d) {
  const Float4 ab_lo = __builtin_shufflevector(a, b, 0, 4, 1, 5);
  const Float4 cd_lo = __builtin_shufflevector(c, d, 0, 4, 1, 5);
  const Float4 ab_hi = __builtin_shufflevector(a, b, 2, 6, 3, 7);
  const Float4 cd_hi = __builtin_shufflevector(c, d, 2, 6, 3, 7);
  a = __builtin_shufflevector(ab_lo, cd_lo, 0, 1, 4, 5);
  b = __builtin_shufflevector(ab_lo, cd_lo, 2, 3, 6, 7);
  c = __builtin_shufflevector(ab_hi, cd_hi, 0, 1, 4, 5);
  d = __builtin_shufflevector(ab_hi, cd_hi, 2, 3, 6, 7);
}

// The controls of a pose as 16 doubles in Control order: HandshapeControls is
// exactly that (thumb spread, bend, mcp, ip, then spread, bend, hook per
// finger), which these checks pin down.
static_assert(std::is_trivially_copyable_v<HandshapeControls> &&
              sizeof(HandshapeControls) == kControlCount * sizeof(double) &&
              offsetof(HandshapeControls, fingers) == 4 * sizeof(double) &&
              sizeof(FingerControls) == 3 * sizeof(double) &&
              offsetof(ThumbControls, bend) == sizeof(double) &&
              offsetof(FingerControls, bend) == sizeof(double));

// Loads `count` poses into the block (count <= kBlock; the rest of the block
// repeats the last pose), clamping every control to its range exactly as
// jointAngles does (in double, then rounded to float). Returns false if a
// control is infinite or NaN: x - x is 0 for every finite x and NaN
// otherwise, summed lane by lane.
HANDSHAPE_BATCH_INLINE bool loadBlock(const BatchConstants& k, const HandshapeControls* poses,
                                      std::size_t count, Block& block) {
  constexpr std::size_t kGroups = kControlCount / 4;
  Double4 lo[kGroups], hi[kGroups], check[kGroups];
  for (std::size_t g = 0; g < kGroups; ++g) {
    std::memcpy(&lo[g], &k.lo[4 * g], sizeof(Double4));
    std::memcpy(&hi[g], &k.hi[4 * g], sizeof(Double4));
    check[g] = Double4{0.0, 0.0, 0.0, 0.0};
  }
  for (std::size_t p0 = 0; p0 < kBlock; p0 += 4) {
    // Four poses, each as 4 groups of 4 controls, transposed into the block.
    Float4 row[4][kGroups];
    for (std::size_t j = 0; j < 4; ++j) {
      const auto* asked =
          reinterpret_cast<const unsigned char*>(&poses[std::min(p0 + j, count - 1)]);
      for (std::size_t g = 0; g < kGroups; ++g) {
        Double4 x;
        std::memcpy(&x, asked + g * sizeof(Double4), sizeof x);
        check[g] += x - x;
        // std::min(std::max(x, lo), hi), lane by lane.
        Double4 used = x < lo[g] ? lo[g] : x;
        used = hi[g] < used ? hi[g] : used;
        row[j][g] = __builtin_convertvector(used, Float4);
      }
    }
    for (std::size_t g = 0; g < kGroups; ++g) {
      transpose4(row[0][g], row[1][g], row[2][g], row[3][g]);
      for (std::size_t j = 0; j < 4; ++j) store4(&block.control[4 * g + j][p0], row[j][g]);
    }
  }
  bool finite = true;
  for (std::size_t g = 0; g < kGroups; ++g)
    for (int lane = 0; lane < 4; ++lane) finite &= check[g][lane] == 0.0;
  return finite;
}

// Writes the first `count` poses of the block to [pose][landmark][xyz]: 4 × 4
// transposes of (4 output rows) × (4 poses), the last group of each pose
// only 3 floats wide (63 = 15 · 4 + 3).
HANDSHAPE_BATCH_INLINE void storeBlock(const Block& block, std::size_t count, float* out) {
  static_assert(kCoordinates == kOutRows - 1, "the last group of rows is 3 wide");
  std::size_t p0 = 0;
  for (; p0 + 4 <= count; p0 += 4) {
    float* dst = out + p0 * kCoordinates;
    auto group = [&](std::size_t i, std::size_t width) {
      Float4 a = load4(&block.out[i][p0]), b = load4(&block.out[i + 1][p0]),
             c = load4(&block.out[i + 2][p0]), d = load4(&block.out[i + 3][p0]);
      transpose4(a, b, c, d);
      std::memcpy(dst + i, &a, width * sizeof(float));
      std::memcpy(dst + kCoordinates + i, &b, width * sizeof(float));
      std::memcpy(dst + 2 * kCoordinates + i, &c, width * sizeof(float));
      std::memcpy(dst + 3 * kCoordinates + i, &d, width * sizeof(float));
    };
#pragma GCC unroll 16
    for (std::size_t i = 0; i + 4 < kOutRows; i += 4) group(i, 4);
    group(kOutRows - 4, 3);
  }
  for (; p0 < count; ++p0)
    for (std::size_t i = 0; i < kCoordinates; ++i) out[p0 * kCoordinates + i] = block.out[i][p0];
}

HANDSHAPE_BATCH_INLINE float clampf(float v, float lo, float hi) {
  return std::min(std::max(v, lo), hi);
}
// clamp(v, 0, 1), written min first: GCC 12 turns the other order with these
// two constants into a branch that keeps the thumb loop from vectorising.
HANDSHAPE_BATCH_INLINE float clamp01f(float v) { return std::max(0.0f, std::min(1.0f, v)); }

// Writes a landmark of pose p into the block's output rows.
HANDSHAPE_BATCH_INLINE void put(Block& block, int landmark, std::size_t p, const float point[3]) {
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) block.out[3 * landmark + i][p] = point[i];
}

// The end of a bone: start + length · (sin β · col0 + cos β · col2).
HANDSHAPE_BATCH_INLINE void boneEnd(const float start[3], float length, float s, float c,
                                    const float col0[3], const float col2[3], float end[3]) {
  const float a = length * s, b = length * c;
#pragma GCC unroll 3
  for (int i = 0; i < 3; ++i) end[i] = start[i] + a * col0[i] + b * col2[i];
}

// The thumb's landmarks for every pose of the block (forward_kinematics.cpp):
// R_z(-θ) · R_x(-φ) · R_z(rest + τ) at the CMC, then MCP and IP about the
// local y. One iteration per pose; GCC vectorises the loop across poses (all
// helpers inline, no branches).
HANDSHAPE_BATCH_INLINE void computeThumb(const BatchConstants& k, Block& block) {
  for (std::size_t p = 0; p < kBlock; ++p) {
    const float spread = block.control[0][p], bend = block.control[1][p];
    // The correlation of thumbJoints (controls.cpp).
    const float spread_factor = clamp01f((spread - k.twist_onset) * k.twist_inverse_span);
    const float bend_factor = clamp01f(bend * k.inverse_full_bend);
    const float twist = k.twist_min + k.twist_span * spread_factor * bend_factor;
    const float mcp = block.control[2][p] * kDegToRadF;
    const float mcp_ip = mcp + block.control[3][p] * kDegToRadF;
    float sa, ca, sb, cb, sc, cc, s1, c1, s2, c2;
    detail::sinCosKernel(-bend * kDegToRadF, sa, ca);
    detail::sinCosKernel(-spread * kDegToRadF, sb, cb);
    detail::sinCosKernel(k.rest_twist + twist * kDegToRadF, sc, cc);
    detail::sinCosKernel(mcp, s1, c1);
    detail::sinCosKernel(mcp_ip, s2, c2);
    // Columns x and z of the metacarpal's frame.
    const float col0[3] = {ca * cc - sa * cb * sc, sa * cc + ca * cb * sc, sb * sc};
    const float col2[3] = {sa * sb, -ca * sb, cb};
    float mcp_point[3], ip_point[3], tip[3];
#pragma GCC unroll 3
    for (int i = 0; i < 3; ++i) mcp_point[i] = k.cmc[i] + k.thumb_length[0] * col2[i];
    boneEnd(mcp_point, k.thumb_length[1], s1, c1, col0, col2, ip_point);
    boneEnd(ip_point, k.thumb_length[2], s2, c2, col0, col2, tip);
    const int l = static_cast<int>(Landmark::ThumbCmc);
    put(block, l, p, k.cmc);
    put(block, l + 1, p, mcp_point);
    put(block, l + 2, p, ip_point);
    put(block, l + 3, p, tip);
    // Wrist: the palm frame's origin.
    const float origin[3] = {0.0f, 0.0f, 0.0f};
    put(block, static_cast<int>(Landmark::Wrist), p, origin);
  }
}

// One finger's landmarks for every pose of the block: R_x(radiation +
// spread) · R_z(q + twist) · R_y(bend) at the MCP, then PIP and DIP about the
// local y.
HANDSHAPE_BATCH_INLINE void computeFinger(const BatchConstants& k, Finger finger, Block& block) {
  const BatchConstants::Finger& g = k.fingers[index(finger)];
  const std::size_t c = 4 + 3 * index(finger);
  const int l = static_cast<int>(mcpLandmark(finger));
  for (std::size_t p = 0; p < kBlock; ++p) {
    const float spread = block.control[c][p], bend = block.control[c + 1][p];
    const float hook = block.control[c + 2][p];
    // The correlations of fingerJoints (controls.cpp).
    const float per_degree =
        spread >= 0.0f ? k.twist_per_degree_positive : k.twist_per_degree_negative;
    const float mcp_bend = clampf(bend, k.mcp_min, k.mcp_max);
    const float pip = std::max(clampf(bend - k.mcp_max, 0.0f, k.pip_max), hook);
    const float dip = clampf(k.dip_per_pip * hook, k.dip_min, k.dip_max);
    const float beta1 = mcp_bend * kDegToRadF;
    const float beta2 = beta1 + pip * kDegToRadF;
    const float beta3 = beta2 + dip * kDegToRadF;
    float sa, ca, sb, cb, s1, c1, s2, c2, s3, c3;
    detail::sinCosKernel(g.radiation + spread * kDegToRadF, sa, ca);
    detail::sinCosKernel(g.convergence + spread * per_degree * kDegToRadF, sb, cb);
    detail::sinCosKernel(beta1, s1, c1);
    detail::sinCosKernel(beta2, s2, c2);
    detail::sinCosKernel(beta3, s3, c3);
    // Columns x and z of R_x(a) · R_z(b).
    const float col0[3] = {cb, ca * sb, sa * sb};
    const float col2[3] = {0.0f, -sa, ca};
    float pip_point[3], dip_point[3], tip[3];
    boneEnd(g.mcp, g.length[0], s1, c1, col0, col2, pip_point);
    boneEnd(pip_point, g.length[1], s2, c2, col0, col2, dip_point);
    boneEnd(dip_point, g.length[2], s3, c3, col0, col2, tip);
    put(block, l, p, g.mcp);
    put(block, l + 1, p, pip_point);
    put(block, l + 2, p, dip_point);
    put(block, l + 3, p, tip);
  }
}

// The whole batch after the constants: load, compute and store block by
// block. Returns false if any control was not finite.
HANDSHAPE_BATCH_TARGETS bool processBlocks(const BatchConstants& k,
                                           const HandshapeControls* controls, std::size_t count,
                                           float* out) {
  Block block;
  std::memset(&block, 0, sizeof block);  // the padding row is read, never written out
  bool finite = true;
  for (std::size_t first = 0; first < count; first += kBlock) {
    const std::size_t n = std::min(kBlock, count - first);
    finite &= loadBlock(k, controls + first, n, block);
    computeThumb(k, block);
    for (Finger f : kFingers) computeFinger(k, f, block);
    storeBlock(block, n, out + first * kCoordinates);
  }
  return finite;
}

}  // namespace

void landmarksBatch(const HandModel& model, std::span<const HandshapeControls> controls,
                    std::span<float> out) {
  HANDSHAPE_ASSERT(out.size() == 3 * kLandmarkCount * controls.size(),
                   "landmarksBatch: out must hold 63 floats per pose");
  if (controls.empty()) return;
  const BatchConstants k = batchConstants(model);
  const bool finite = processBlocks(k, controls.data(), controls.size(), out.data());
  // Checked after the whole batch (the output is then unspecified).
  HANDSHAPE_ASSERT(finite, "controls must be finite (parsers reject NaN/inf)");
}

}  // namespace handshape
