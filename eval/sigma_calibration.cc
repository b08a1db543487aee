#include "eval/sigma_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "util/statistics.h"

namespace fls3d {
namespace {

struct Pair {
  double sigma;
  double error;  // |estimate − truth|
};

// The statistics of pairs[begin, end), sorted by σ.
SigmaCalibrationStats Stats(const std::vector<Pair>& pairs, size_t begin,
                            size_t end) {
  SigmaCalibrationStats c;
  c.num_pixels = static_cast<int>(end - begin);
  if (end <= begin) return c;
  c.sigma_lo_rad = pairs[begin].sigma;
  c.sigma_hi_rad = pairs[end - 1].sigma;
  double sigma2 = 0, error2 = 0, z2 = 0;
  int within[3] = {0, 0, 0};
  std::vector<double> sigmas, errors;
  for (size_t k = begin; k < end; ++k) {
    const Pair& p = pairs[k];
    sigma2 += p.sigma * p.sigma;
    error2 += p.error * p.error;
    z2 += (p.error / p.sigma) * (p.error / p.sigma);
    for (int m = 0; m < 3; ++m) within[m] += p.error <= (m + 1) * p.sigma;
    sigmas.push_back(p.sigma);
    errors.push_back(p.error);
  }
  const double count = static_cast<double>(c.num_pixels);
  c.rms_sigma_rad = std::sqrt(sigma2 / count);
  c.rms_error_rad = std::sqrt(error2 / count);
  c.rms_z = std::sqrt(z2 / count);
  c.within_1_sigma = within[0] / count;
  c.within_2_sigma = within[1] / count;
  c.within_3_sigma = within[2] / count;
  const double median_error = Median(&errors);
  c.median_sigma_over_abs_error = median_error > 0.0
                                      ? Median(&sigmas) / median_error
                                      : std::numeric_limits<double>::infinity();
  return c;
}

}  // namespace

SigmaCalibration CalibrateSigma(const Image& estimate, const Image& truth,
                                const Image& sigma, int num_bands) {
  std::vector<Pair> pairs;
  for (size_t p = 0; p < truth.size(); ++p) {
    const double e = estimate.data()[p], t = truth.data()[p],
                 s = sigma.data()[p];
    if (!std::isfinite(e) || !std::isfinite(t) || !std::isfinite(s) ||
        !(s > 0.0)) {
      continue;
    }
    pairs.push_back({s, std::abs(e - t)});
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& a, const Pair& b) { return a.sigma < b.sigma; });
  SigmaCalibration c;
  static_cast<SigmaCalibrationStats&>(c) = Stats(pairs, 0, pairs.size());
  const size_t bands =
      std::min(pairs.size(), static_cast<size_t>(std::max(1, num_bands)));
  for (size_t b = 0; b < bands; ++b) {
    c.bands.push_back(
        Stats(pairs, b * pairs.size() / bands, (b + 1) * pairs.size() / bands));
  }
  return c;
}

}  // namespace fls3d
