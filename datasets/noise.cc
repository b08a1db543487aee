#include "datasets/noise.h"

#include <cmath>

#include "datasets/random.h"

namespace fls3d {
namespace {

// 16 unit gradients at multiples of 22.5 degrees, as literals so that no
// platform's libm is involved.
constexpr double kGradients[16][2] = {
    {1.0, 0.0},
    {0.9238795325112867, 0.3826834323650898},
    {0.7071067811865476, 0.7071067811865476},
    {0.3826834323650898, 0.9238795325112867},
    {0.0, 1.0},
    {-0.3826834323650898, 0.9238795325112867},
    {-0.7071067811865476, 0.7071067811865476},
    {-0.9238795325112867, 0.3826834323650898},
    {-1.0, 0.0},
    {-0.9238795325112867, -0.3826834323650898},
    {-0.7071067811865476, -0.7071067811865476},
    {-0.3826834323650898, -0.9238795325112867},
    {0.0, -1.0},
    {0.3826834323650898, -0.9238795325112867},
    {0.7071067811865476, -0.7071067811865476},
    {0.9238795325112867, -0.3826834323650898},
};

inline double Fade(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

inline double Corner(int64_t ix, int64_t iy, uint64_t seed, double dx,
                     double dy) {
  const uint64_t h =
      Mix64(seed ^ Mix64(static_cast<uint64_t>(ix) * 0x9E3779B97F4A7C15ull ^
                         Mix64(static_cast<uint64_t>(iy))));
  const double* g = kGradients[h >> 60];
  return g[0] * dx + g[1] * dy;
}

}  // namespace

double GradientNoise(double x, double y, uint64_t seed) {
  const double fx0 = std::floor(x);
  const double fy0 = std::floor(y);
  const int64_t ix = static_cast<int64_t>(fx0);
  const int64_t iy = static_cast<int64_t>(fy0);
  const double dx = x - fx0;
  const double dy = y - fy0;
  const double n00 = Corner(ix, iy, seed, dx, dy);
  const double n10 = Corner(ix + 1, iy, seed, dx - 1.0, dy);
  const double n01 = Corner(ix, iy + 1, seed, dx, dy - 1.0);
  const double n11 = Corner(ix + 1, iy + 1, seed, dx - 1.0, dy - 1.0);
  const double u = Fade(dx);
  const double v = Fade(dy);
  const double a = n00 + u * (n10 - n00);
  const double b = n01 + u * (n11 - n01);
  // The raw range is about [-0.71, 0.71]; scale to about [-1, 1].
  return 1.4142135623730951 * (a + v * (b - a));
}

double Fbm(double x, double y, const OctaveOptions& options, uint64_t seed) {
  double sum = 0.0, norm = 0.0, amplitude = 1.0, frequency = 1.0;
  for (int i = 0; i < options.octaves; ++i) {
    sum += amplitude *
           GradientNoise(x * frequency, y * frequency, DeriveSeed(seed, i));
    norm += amplitude;
    amplitude *= options.gain;
    frequency *= options.lacunarity;
  }
  return norm > 0.0 ? sum / norm : 0.0;
}

double HeteroTerrain(double x, double y, const OctaveOptions& options,
                     uint64_t seed) {
  double value = options.offset + GradientNoise(x, y, DeriveSeed(seed, 0));
  double amplitude = 1.0, frequency = 1.0;
  for (int i = 1; i < options.octaves; ++i) {
    amplitude *= options.gain;
    frequency *= options.lacunarity;
    const double n =
        GradientNoise(x * frequency, y * frequency, DeriveSeed(seed, i));
    value += (n + options.offset) * amplitude * value;
  }
  return value;
}

}  // namespace fls3d
