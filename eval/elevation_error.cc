#include "eval/elevation_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/statistics.h"

namespace fls3d {

ElevationErrorStats CompareElevation(const Image& estimate,
                                     const Image& truth) {
  ElevationErrorStats stats;
  if (estimate.rows() != truth.rows() || estimate.cols() != truth.cols()) {
    return stats;
  }
  std::vector<double> errors;
  for (size_t p = 0; p < truth.size(); ++p) {
    const double e = estimate.data()[p], t = truth.data()[p];
    if (!std::isfinite(t)) continue;
    ++stats.num_truth_pixels;
    if (std::isfinite(e)) errors.push_back(std::abs(e - t));
  }
  stats.num_pixels = static_cast<int>(errors.size());
  if (errors.empty()) return stats;
  double sum = 0.0;
  for (double e : errors) sum += e;
  stats.mae_rad = sum / errors.size();
  stats.median_abs_error_rad = Median(&errors);
  return stats;
}

}  // namespace fls3d
