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
  // Receiver gain changes between pings, applied before the noise: a
  // per-frame gain g = exp(σ_g N(0, 1)) (auto gain; 0.1 ≈ 10%), and a
  // per-frame time-varied gain curve (r / r_mid)^δ with δ ~ N(0, σ_tvg²)
  // (r_mid the middle of the imaged range; the TVG slope drifts).
  double gain_jitter = 0.0;  // σ_g, log-gain per frame, [0, 1]
  double tvg_jitter = 0.0;   // σ_tvg, TVG exponent per frame, [0, 4]

  bool Check(std::string* error) const;
};

// Noise is drawn row-major, so a given seed gives the same image everywhere.
void ApplySensorNoise(const SensorNoiseOptions& options, uint64_t seed,
                      Image* image);

// The per-frame receiver gain (gain_jitter, tvg_jitter) of a frame whose row
// i images range range_min_m + (i + 0.5) range_step_m; clamped to [0, 1].
// Its own random stream: frames keep their speckle when the gain changes.
void ApplyReceiverGain(const SensorNoiseOptions& options, uint64_t seed,
                       double range_min_m, double range_step_m, Image* image);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_SENSOR_NOISE_H_
