#pragma once
// Summary statistics of measured figures (residuals, distances, latencies),
// one definition for every report that prints a median or a p95.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace handshape {

/// The p-quantile of `values` (p in [0, 1], clamped), by linear
/// interpolation between the closest ranks (0.5: the median, the mean of the
/// two middle values for an even count); 0 for no values.
inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(p, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace handshape
