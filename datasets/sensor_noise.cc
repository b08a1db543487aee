#include "datasets/sensor_noise.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "datasets/random.h"

namespace fls3d {

bool SensorNoiseOptions::Check(std::string* error) const {
  std::ostringstream s;
  if (!(speckle_looks >= 0.0 && speckle_looks <= 1e6)) {
    s << "speckle_looks = " << speckle_looks << " must be in [0, 1e6]";
  } else if (!(gaussian_sigma >= 0.0 && gaussian_sigma <= 1.0)) {
    s << "gaussian_sigma = " << gaussian_sigma << " must be in [0, 1]";
  } else if (!(gain_jitter >= 0.0 && gain_jitter <= 1.0)) {
    s << "gain_jitter = " << gain_jitter << " must be in [0, 1]";
  } else if (!(tvg_jitter >= 0.0 && tvg_jitter <= 4.0)) {
    s << "tvg_jitter = " << tvg_jitter << " must be in [0, 4]";
  } else {
    return true;
  }
  if (error != nullptr) *error = s.str();
  return false;
}

void ApplySensorNoise(const SensorNoiseOptions& options, uint64_t seed,
                      Image* image) {
  if (options.speckle_looks <= 0.0 && options.gaussian_sigma <= 0.0) return;
  Random random(seed);
  float* data = image->data();
  for (size_t k = 0; k < image->size(); ++k) {
    double v = data[k];
    if (options.speckle_looks > 0.0) {
      v *= random.UnitMeanGamma(options.speckle_looks);
    }
    if (options.gaussian_sigma > 0.0) {
      v += options.gaussian_sigma * random.Normal();
    }
    data[k] = static_cast<float>(std::min(std::max(v, 0.0), 1.0));
  }
}

void ApplyReceiverGain(const SensorNoiseOptions& options, uint64_t seed,
                       double range_min_m, double range_step_m, Image* image) {
  if (options.gain_jitter <= 0.0 && options.tvg_jitter <= 0.0) return;
  Random random(DeriveSeed(seed, 0x6761696e));  // "gain"
  const double gain = std::exp(options.gain_jitter * random.Normal());
  const double tvg_exponent = options.tvg_jitter * random.Normal();
  const int rows = image->rows(), cols = image->cols();
  const double mid_m = range_min_m + 0.5 * rows * range_step_m;
  for (int i = 0; i < rows; ++i) {
    const double range_m = range_min_m + (i + 0.5) * range_step_m;
    const double factor = gain * std::pow(range_m / mid_m, tvg_exponent);
    for (int j = 0; j < cols; ++j) {
      const double v = (*image)(i, j) * factor;
      (*image)(i, j) = static_cast<float>(std::min(std::max(v, 0.0), 1.0));
    }
  }
}

}  // namespace fls3d
