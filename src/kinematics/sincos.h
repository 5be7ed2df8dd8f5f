#pragma once
// Sine and cosine written so that GCC vectorises loops over them (private to
// src/kinematics). std::sin and std::cos are library calls, which a loop
// cannot vectorise without -ffast-math (glibc's vector variants are only
// declared under __FAST_MATH__); forward kinematics needs 25 sine-cosine
// pairs per pose, and as calls they cost more than everything else in it.
//
// Method (both precisions): Cody-Waite reduction x = k·π/2 + r with
// |r| <= π/4 (+ rounding), π/2 split into parts whose leading part has
// trailing zero bits so that k·part is exact; then minimax polynomials for
// sin and cos on [-π/4, π/4] (odd degree 13 and even degree 14 in double,
// 7 and 8 in float); then the quadrant of k picks and signs the results. The
// rounding to an integer k uses the 1.5·2^52 (2^23) trick and the quadrant
// comes from the low bits of that sum, so there are no float-to-int
// conversions (undefined for NaN) and no branches or compares.
//
// Accuracy (absolute error against a far more precise reference): the
// worst over 2 million random angles was 0.78 ulp of 1 (1.7e-16) in double
// for |x| <= kSinCosDoubleDomain and 0.79 ulp of 1 (9.5e-8) in float for
// |x| <= kSinCosFloatDomain, with or without FMA contraction;
// tests/unit/kinematics/sincos_test.cpp holds both to 2 ulp of 1. Outside
// the domain the kernel says so (its return value); its results there lose
// accuracy gradually, without undefined behaviour, and NaN gives NaN.
// sinCos() below then falls back to std::sin and std::cos.
//
// The constants: π/2 to 60 digits (Machin's formula) split into the parts
// below; the polynomial coefficients come from a Remez exchange on the
// absolute error over [0, π/4] in 60-digit decimal arithmetic
// (scripts/derive_sincos_coefficients.py prints them all) (the
// approximation errors alone are 1.9e-17 and 8.1e-19 in double, 8.2e-9 and
// 6.0e-10 in float; the rest of the error is rounding).

#include <bit>
#include <cmath>
#include <cstdint>

namespace handshape::detail {

/// |x| up to which the double kernel meets its stated accuracy (|k| < 2^20,
/// so that k·kPio2Hi is exact; the kernel accepts up to about 1.6e6).
inline constexpr double kSinCosDoubleDomain = 1.0e6;
/// |x| up to which the float kernel meets its stated accuracy (|k| < 2^13,
/// so that k·kPio2Hi and k·kPio2Mid are exact; it accepts up to about 12867).
inline constexpr float kSinCosFloatDomain = 12000.0f;

/// sin and cos of x, double precision. Inline so that a loop calling it can
/// be vectorised. Returns 0 when x is within the kernel's domain (|k| < 2^20,
/// which includes |x| <= kSinCosDoubleDomain) and nonzero otherwise (also for
/// NaN and infinity), so a loop can OR the flags and check once.
inline std::uint64_t sinCosKernel(double x, double& s, double& c) {
  // π/2 = kPio2Hi (33 bits, so k·kPio2Hi is exact for |k| < 2^20) + kPio2Lo.
  // Two parts suffice for an absolute error: k·kPio2Lo is off by at most
  // |k|·1e-26.
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kPio2Hi = 0x1.921fb544p+0;
  constexpr double kPio2Lo = 0x1.0b4611a626331p-34;
  constexpr double kRound = 0x1.8p52;
  const double t = x * kTwoOverPi + kRound;
  const double k = t - kRound;
  const std::uint64_t quadrant = std::bit_cast<std::uint64_t>(t);
  // k as a two's-complement integer (for |k| < 2^51); NaN and infinity give
  // huge values.
  const std::uint64_t k_bits = quadrant - std::bit_cast<std::uint64_t>(kRound);
  const double r = (x - k * kPio2Hi) - k * kPio2Lo;
  const double r2 = r * r;
  constexpr double s3 = -0x1.5555555555555p-3, s5 = 0x1.1111111110fc6p-7,
                   s7 = -0x1.a01a019f5f8b1p-13, s9 = 0x1.71de388b1b1ccp-19,
                   s11 = -0x1.ae60e30a2bcf0p-26, s13 = 0x1.5e4d067b2b2c4p-33;
  constexpr double c4 = 0x1.5555555555555p-5, c6 = -0x1.6c16c16c16b71p-10,
                   c8 = 0x1.a01a019fbcb61p-16, c10 = -0x1.27e4fa923b10bp-22,
                   c12 = 0x1.1eebd50299a2ep-29, c14 = -0x1.90bf9d14f576cp-37;
  const double sp = r + r * r2 * (s3 + r2 * (s5 + r2 * (s7 + r2 * (s9 + r2 * (s11 + r2 * s13)))));
  const double cp =
      1.0 - 0.5 * r2 + r2 * r2 * (c4 + r2 * (c6 + r2 * (c8 + r2 * (c10 + r2 * (c12 + r2 * c14)))));
  // Quadrant q: sin x = (sp, cp, -sp, -cp)[q], cos x = (cp, -sp, -cp, sp)[q].
  // Selected with bit masks rather than a comparison: SSE2 has no 64-bit
  // integer compare, and a compare would keep the loop from vectorising.
  const std::uint64_t odd = 0 - (quadrant & 1);  // all ones in odd quadrants
  const std::uint64_t sin_sign = (quadrant & 2) << 62;
  const std::uint64_t cos_sign = ((quadrant + 1) & 2) << 62;
  const std::uint64_t sp_bits = std::bit_cast<std::uint64_t>(sp);
  const std::uint64_t cp_bits = std::bit_cast<std::uint64_t>(cp);
  s = std::bit_cast<double>(((cp_bits & odd) | (sp_bits & ~odd)) ^ sin_sign);
  c = std::bit_cast<double>(((sp_bits & odd) | (cp_bits & ~odd)) ^ cos_sign);
  return (k_bits + (std::uint64_t{1} << 20)) >> 21;  // 0 iff -2^20 <= k < 2^20
}

/// sin and cos of x, single precision. Returns 0 when x is within the
/// kernel's domain (|k| < 2^13, which includes |x| <= kSinCosFloatDomain) and
/// nonzero otherwise (also for NaN and infinity).
inline std::uint32_t sinCosKernel(float x, float& s, float& c) {
  // π/2 = kPio2Hi (9 bits) + kPio2Mid (11 bits) + kPio2Lo (24 bits).
  constexpr float kTwoOverPi = 0x1.45f306p-1f;
  constexpr float kPio2Hi = 0x1.92p+0f;
  constexpr float kPio2Mid = 0x1.fb4p-12f;
  constexpr float kPio2Lo = 0x1.4442d2p-24f;
  constexpr float kRound = 0x1.8p23f;
  const float t = x * kTwoOverPi + kRound;
  const float k = t - kRound;
  const std::uint32_t quadrant = std::bit_cast<std::uint32_t>(t);
  const std::uint32_t k_bits = quadrant - std::bit_cast<std::uint32_t>(kRound);
  const float r = ((x - k * kPio2Hi) - k * kPio2Mid) - k * kPio2Lo;
  const float r2 = r * r;
  // The exchange's coefficients, rounded to float by the compiler.
  constexpr float s3 = -0x1.5555524f1977bp-3f, s5 = 0x1.110b4f941d531p-7f,
                  s7 = -0x1.9a591a103808ep-13f;
  constexpr float c4 = 0x1.5555541f2b466p-5f, c6 = -0x1.6c1224e625140p-10f,
                  c8 = 0x1.9b7e576450609p-16f;
  const float sp = r + r * r2 * (s3 + r2 * (s5 + r2 * s7));
  const float cp = 1.0f - 0.5f * r2 + r2 * r2 * (c4 + r2 * (c6 + r2 * c8));
  const std::uint32_t odd = 0u - (quadrant & 1u);
  const std::uint32_t sin_sign = (quadrant & 2u) << 30;
  const std::uint32_t cos_sign = ((quadrant + 1u) & 2u) << 30;
  const std::uint32_t sp_bits = std::bit_cast<std::uint32_t>(sp);
  const std::uint32_t cp_bits = std::bit_cast<std::uint32_t>(cp);
  s = std::bit_cast<float>(((cp_bits & odd) | (sp_bits & ~odd)) ^ sin_sign);
  c = std::bit_cast<float>(((sp_bits & odd) | (cp_bits & ~odd)) ^ cos_sign);
  return (k_bits + (1u << 13)) >> 14;  // 0 iff -2^13 <= k < 2^13
}

/// sin and cos of n angles (double): the vectorised kernel, or std::sin and
/// std::cos for the whole array when any angle lies outside the kernel's
/// domain (huge or non-finite angles), so every input gets an accurate answer.
inline void sinCos(const double* x, double* s, double* c, int n) {
  std::uint64_t outside = 0;
  for (int i = 0; i < n; ++i) outside |= sinCosKernel(x[i], s[i], c[i]);
  if (outside != 0) [[unlikely]] {
    for (int i = 0; i < n; ++i) {
      s[i] = std::sin(x[i]);
      c[i] = std::cos(x[i]);
    }
  }
}

}  // namespace handshape::detail
