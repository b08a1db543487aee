// Seeded, platform-independent random numbers for the simulator. The standard
// library's distributions (std::uniform_real_distribution, std::normal_...)
// are implementation-defined, so the same seed could give different datasets
// on different compilers; here only std::mt19937_64's raw output (fully
// specified by the standard) and our own mappings are used.
#ifndef FLS3D_DATASETS_RANDOM_H_
#define FLS3D_DATASETS_RANDOM_H_

#include <cstdint>
#include <random>

namespace fls3d {

// SplitMix64's finalizer: a bijective 64-bit mix, used to hash lattice
// coordinates (noise) and to derive independent seeds from (seed, index).
inline uint64_t Mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// A seed for the stream `index` of the generator seeded with `seed`.
inline uint64_t DeriveSeed(uint64_t seed, uint64_t index) {
  return Mix64(Mix64(seed) ^ Mix64(index + 0x632BE59BD9B4E019ull));
}

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1): the top 53 bits of one raw draw.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // +1 or -1 with equal probability.
  double Sign() { return (engine_() >> 63) ? 1.0 : -1.0; }
  // Standard normal (Box-Muller, one value per call).
  double Normal();
  // Gamma(shape, scale = 1 / shape): mean 1, variance 1 / shape
  // (Marsaglia-Tsang). shape > 0.
  double UnitMeanGamma(double shape);

 private:
  std::mt19937_64 engine_;
};

}  // namespace fls3d

#endif  // FLS3D_DATASETS_RANDOM_H_
