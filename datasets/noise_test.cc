#include "datasets/noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "datasets/random.h"
#include "datasets/sensor_noise.h"
#include "datasets/terrain.h"

namespace fls3d {
namespace {

TEST(NoiseTest, GradientNoiseIsBoundedSeededAndZeroOnLattice) {
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 2000; ++i) {
    const double x = -50.0 + 0.0731 * i, y = 13.0 - 0.0517 * i;
    const double v = GradientNoise(x, y, 3);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    EXPECT_EQ(v, GradientNoise(x, y, 3));
  }
  EXPECT_LT(lo, -0.3);
  EXPECT_GT(hi, 0.3);
  EXPECT_GE(lo, -1.01);
  EXPECT_LE(hi, 1.01);
  EXPECT_EQ(GradientNoise(4.0, -7.0, 3), 0.0);
  EXPECT_NE(GradientNoise(0.5, 0.5, 3), GradientNoise(0.5, 0.5, 4));
}

TEST(NoiseTest, RandomIsReproducibleAndHasTheRightMoments) {
  // Pinned values: std::mt19937_64's raw output is specified by the standard,
  // so these hold on every platform.
  Random a(42), b(42);
  EXPECT_EQ(a.Uniform(), b.Uniform());
  double sum = 0.0, sum2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double g = a.UnitMeanGamma(4.0);
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(sum2 / n - mean * mean, 0.25, 0.02);
}

TEST(NoiseTest, TerrainHasRequestedReliefAndBoundedSlope) {
  TerrainOptions options;
  options.extent_m = 6.0;
  options.cell_m = 0.02;
  options.relief_m = 0.05;
  const Heightfield field = GenerateTerrain(options, 5);
  double sum = 0.0, sum2 = 0.0;
  for (int iy = 0; iy < field.nodes_y(); ++iy) {
    for (int ix = 0; ix < field.nodes_x(); ++ix) {
      sum += field.node(ix, iy);
      sum2 += field.node(ix, iy) * field.node(ix, iy);
    }
  }
  const double count = field.nodes_x() * field.nodes_y();
  EXPECT_NEAR(sum / count, 0.0, 1e-6);
  EXPECT_NEAR(std::sqrt(sum2 / count), 0.05, 1e-4);
  EXPECT_GT(field.max_slope(), 0.0);
  EXPECT_LT(field.max_slope(), 3.0);
  const Eigen::Vector3d n = field.Normal(3.0, 3.0);
  EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  EXPECT_LT(n.z(), 0.0);  // into the water (z down)
  std::string error;
  options.noise = "perlin";
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("noise"), std::string::npos);
}

TEST(NoiseTest, SensorNoiseIsSeededAndMeanPreserving) {
  Image a(64, 64, 0.5f), b(64, 64, 0.5f), c(64, 64, 0.5f);
  SensorNoiseOptions options;
  options.speckle_looks = 8.0;
  options.gaussian_sigma = 0.01;
  ApplySensorNoise(options, 9, &a);
  ApplySensorNoise(options, 9, &b);
  ApplySensorNoise(options, 10, &c);
  EXPECT_EQ(a.values(), b.values());
  EXPECT_NE(a.values(), c.values());
  double sum = 0.0;
  for (float v : a.values()) sum += v;
  EXPECT_NEAR(sum / a.size(), 0.5, 0.01);
}

// Per-frame receiver gain: one factor for the whole frame (gain jitter),
// a power of range (TVG drift), seeded, and independent between seeds.
TEST(NoiseTest, ReceiverGainIsPerFrameAndSmoothInRange) {
  SensorNoiseOptions options;
  options.gain_jitter = 0.1;
  std::vector<double> gains;
  for (uint64_t seed = 1; seed <= 200; ++seed) {
    Image image(8, 4, 0.5f);
    ApplyReceiverGain(options, seed, 2.0, 0.01, &image);
    for (float v : image.values()) ASSERT_EQ(v, image(0, 0));
    gains.push_back(std::log(image(0, 0) / 0.5));
  }
  double mean = 0.0, var = 0.0;
  for (double g : gains) mean += g / gains.size();
  for (double g : gains) var += (g - mean) * (g - mean) / gains.size();
  EXPECT_NEAR(std::sqrt(var), 0.1, 0.02);
  EXPECT_NEAR(mean, 0.0, 0.03);

  options.gain_jitter = 0.0;
  options.tvg_jitter = 0.5;
  Image a(100, 2, 0.4f), b(100, 2, 0.4f);
  ApplyReceiverGain(options, 3, 2.0, 0.02, &a);
  ApplyReceiverGain(options, 3, 2.0, 0.02, &b);
  EXPECT_EQ(a.values(), b.values());
  // factor = (r / r_mid)^δ: log factor is linear in log r with one slope.
  const double r0 = 2.01, r1 = 2.99, rmid = 3.0;
  const double delta0 = std::log(a(0, 0) / 0.4) / std::log(r0 / rmid);
  const double delta1 = std::log(a(49, 0) / 0.4) / std::log(r1 / rmid);
  EXPECT_NEAR(delta0, delta1, 1e-3 * std::abs(delta0) + 1e-4);
  EXPECT_GT(std::abs(delta0), 1e-3);
  // Off by default: the image is untouched.
  Image c(4, 4, 0.3f);
  ApplyReceiverGain(SensorNoiseOptions(), 3, 2.0, 0.02, &c);
  for (float v : c.values()) EXPECT_EQ(v, 0.3f);
}

}  // namespace
}  // namespace fls3d
