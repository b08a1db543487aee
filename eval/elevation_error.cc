#include "eval/elevation_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

double Median(std::vector<double>* values) {
  const size_t n = values->size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = values->begin() + n / 2;
  std::nth_element(values->begin(), middle, values->end());
  if (n % 2 == 1) return *middle;
  // The lower middle is the largest value before `middle`.
  const double lower = *std::max_element(values->begin(), middle);
  return 0.5 * (lower + *middle);
}

}  // namespace fls3d
