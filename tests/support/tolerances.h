#pragma once
// Named tolerances for the test suite. Each says what it covers and why.

namespace handshape::testing {

/// Exact arithmetic on angles (degrees) that only passes through a few
/// multiplications and conversions: a few ulps of 100.
inline constexpr double kAngleExactDeg = 1e-9;
/// Positions computed along different but equivalent paths (a different
/// rotation composition, another library's FK): 1e-9 mm (docs/crosscheck.md).
inline constexpr double kPositionCrossCheckMm = 1e-9;
/// Rotation-matrix entries computed along different but equivalent paths
/// (another library's FK): a few ulps of 1 after a chain of products.
inline constexpr double kRotationCrossCheck = 1e-12;
/// The single-precision batch (landmarksBatch) against the double path, mm.
/// A float carries 2^-24 ≈ 6e-8 relative error; landmarks lie up to ~250 mm
/// from the wrist, so each rounding of a coordinate costs ~1.5e-5 mm, and
/// each of a chain's ~5 angles (float degrees → radians, sums, sin/cos at
/// ~1e-7) moves a point by up to ~200 mm × 3e-7 = 6e-5 mm. Summed over a
/// chain that is a few 1e-4 mm at worst (measured: 3.3e-5 mm over 10^4
/// poses); 1e-3 mm keeps a margin of ~3 over the estimate.
inline constexpr double kBatchFloatMm = 1e-3;
/// Orthonormality of rotation matrices after a chain of products.
inline constexpr double kOrthonormality = 1e-12;
/// Lengths preserved through FK (segment lengths in mm, up to ~50 mm).
inline constexpr double kLengthMm = 1e-9;

}  // namespace handshape::testing
