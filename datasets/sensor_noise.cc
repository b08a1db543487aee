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

}  // namespace fls3d
