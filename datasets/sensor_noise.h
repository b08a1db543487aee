// Sensor noise applied to a rendered (noise-free) image: multiplicative
// speckle I · G with G ~ Gamma(L, 1/L) (mean 1, L "looks"; fully developed
// speckle of L averaged looks), then additive Gaussian N(0, σ²), clamped to
// [0, 1]. Seeded and platform-independent (random.h).
#ifndef FLS3D_DATASETS_SENSOR_NOISE_H_
#define FLS3D_DATASETS_SENSOR_NOISE_H_

#include <cstdint>
#include <string>

#include "solver/image.h"

namespace fls3d {

struct SensorNoiseOptions {
  double speckle_looks = 0.0;   // L of the gamma speckle; 0 = no speckle
  double gaussian_sigma = 0.0;  // σ of the additive noise [intensity]

  bool Check(std::string* error) const;
};

// Noise is drawn row-major, so a given seed gives the same image everywhere.
void ApplySensorNoise(const SensorNoiseOptions& options, uint64_t seed,
                      Image* image);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_SENSOR_NOISE_H_
