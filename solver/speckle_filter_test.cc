#include "solver/speckle_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "solver/elevation_solver.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

using test_util::Mae;
using test_util::Roll;
using test_util::SmallSonar;

// Multiplies every pixel by unit-mean Gamma(looks) speckle, as the
// simulator does (datasets/sensor_noise.h).
void ApplySpeckle(double looks, unsigned seed, Image* image) {
  std::mt19937 random(seed);
  std::gamma_distribution<double> gamma(looks, 1.0 / looks);
  for (size_t p = 0; p < image->size(); ++p) {
    image->data()[p] = static_cast<float>(image->data()[p] * gamma(random));
  }
}

// The variance of the interior pixels (a border of `margin` left out).
double InteriorVariance(const Image& image, int margin) {
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  for (int r = margin; r < image.rows() - margin; ++r) {
    for (int c = margin; c < image.cols() - margin; ++c) {
      sum += image(r, c);
      sum_sq += image(r, c) * image(r, c);
      ++n;
    }
  }
  const double mean = sum / n;
  return sum_sq / n - mean * mean;
}

// Fully developed speckle of L looks has a log-intensity spread of
// sqrt(trigamma(L)): 0.253 for L = 16, 0.533 for L = 4.
TEST(SpeckleFilterTest, RelativeNoiseMeasuresSpeckle) {
  const Mask all(200, 100, 1);
  Image sixteen(200, 100, 0.4f), four(200, 100, 0.4f);
  ApplySpeckle(16.0, 1, &sixteen);
  ApplySpeckle(4.0, 2, &four);
  EXPECT_NEAR(RelativeNoise(sixteen, all, kSpeckleMinIntensity), 0.253, 0.025);
  EXPECT_GT(RelativeNoise(four, all, kSpeckleMinIntensity), 0.4);
  EXPECT_EQ(RelativeNoise(Image(200, 100, 0.4f), all, kSpeckleMinIntensity),
            0.0);
}

// Only pairs in the mask and above the intensity floor count.
TEST(SpeckleFilterTest, RelativeNoiseIgnoresMaskedAndDarkPixels) {
  Image image(200, 100, 0.4f);
  Mask mask(200, 100, 1);
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 50; ++c) {
      mask[static_cast<size_t>(r) * 100 + c] = 0;  // masked out
      image(r, c) = 0.4f * (1.0f + 0.5f * ((r + c) % 2));
    }
    // Dark and alternating: log steps of 1.1 were it counted.
    for (int c = 50; c < 60; ++c) image(r, c) = r % 2 ? 0.01f : 0.03f;
  }
  EXPECT_EQ(RelativeNoise(image, mask, 0.05), 0.0);
  EXPECT_GT(RelativeNoise(image, Mask(200, 100, 1), 0.0), 0.1);
}

// The test scene's texture alone stays below the solver's threshold, so
// clean images are not smoothed; speckled ones are. (Measured 0.083 at
// this 128x32 sonar's coarse range bins; 512x128 renders give 0.04-0.07.)
TEST(SpeckleFilterTest, CleanTextureIsNotSpeckle) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  const double threshold = ElevationSolverOptions().speckle_min_relative_noise;
  EXPECT_LT(RelativeNoise(data.target, data.mask, kSpeckleMinIntensity),
            threshold);
  ApplySpeckle(64.0, 3, &data.target);
  EXPECT_GT(RelativeNoise(data.target, data.mask, kSpeckleMinIntensity),
            threshold);
}

// A normalized Gaussian: a constant stays (borders included) and white
// noise's variance falls by 1 / (4 π σ²) (0.080 for σ = 1 px).
TEST(SpeckleFilterTest, GaussianSmoothKeepsLevelAndAveragesNoise) {
  Image constant(40, 30, 0.3f);
  GaussianSmooth(1.0, &constant);
  for (float v : constant.values()) EXPECT_NEAR(v, 0.3f, 1e-6f);

  Image noise(200, 200, 0.0f);
  std::mt19937 random(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (size_t p = 0; p < noise.size(); ++p) {
    noise.data()[p] = static_cast<float>(normal(random));
  }
  const double before = InteriorVariance(noise, 3);
  GaussianSmooth(1.0, &noise);
  EXPECT_NEAR(InteriorVariance(noise, 3) / before, 1.0 / (4.0 * M_PI), 0.01);
}

// GaussianSmooth against the convolution written plainly with its kernel
// (GaussianSmoothKeepsLevelAndAveragesNoise checks the kernel): per pixel,
// the taps k = -radius..radius of each pass summed in doubles in that
// order, the borders clamped. The blocked passes sum the same products in
// the same order, so every float agrees exactly: on sizes that are not
// whole blocks and on images shorter than the kernel (a wrong border or
// block tail shows as a differing pixel).
TEST(SpeckleFilterTest, GaussianSmoothEqualsThePlainConvolution) {
  // One pass along rows (dr = 1) or columns (dc = 1).
  auto pass = [](const std::vector<double>& weight, int dr, int dc,
                 const Image& image) {
    const int radius = static_cast<int>(weight.size()) - 1;
    const int rows = image.rows(), cols = image.cols();
    Image out(rows, cols, 0.0f);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) {
        double sum = 0.0;
        for (int k = -radius; k <= radius; ++k) {
          sum +=
              weight[std::abs(k)] * image(std::clamp(r + dr * k, 0, rows - 1),
                                          std::clamp(c + dc * k, 0, cols - 1));
        }
        out(r, c) = static_cast<float>(sum);
      }
    }
    return out;
  };
  std::mt19937 random(9);
  std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
  for (const auto& [rows, cols] :
       {std::pair<int, int>{37, 21}, {5, 40}, {64, 16}, {1, 3}}) {
    Image image(rows, cols, 0.0f);
    for (size_t p = 0; p < image.size(); ++p) {
      image.data()[p] = uniform(random);
    }
    for (double sigma_px : {0.4, 1.0, 8.0}) {
      Image smoothed = image;
      GaussianSmooth(sigma_px, &smoothed);
      const std::vector<double> weight = GaussianHalfKernel(sigma_px);
      const Image expected = pass(weight, 0, 1, pass(weight, 1, 0, image));
      for (size_t p = 0; p < image.size(); ++p) {
        ASSERT_EQ(smoothed.data()[p], expected.data()[p])
            << rows << "x" << cols << ", sigma " << sigma_px << ", pixel " << p;
      }
    }
  }
}

// On a speckled plane triplet the solver smooths the finest level (and
// says so), which brings the elevation error down against the truth.
TEST(SpeckleFilterTest, SolverSmoothsSpeckledImagesOnly) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  auto solve = [&](const ElevationSolverOptions& options,
                   SolveSummary* summary) {
    ElevationSolution solution;
    std::string error;
    EXPECT_TRUE(SolveElevation(options, data, &solution, summary, &error))
        << error;
    int count = 0;
    return Mae(solution.elevation_rad, truth, &count);
  };
  const ElevationSolverOptions defaults;
  SolveSummary clean;
  solve(defaults, &clean);
  EXPECT_EQ(clean.speckle_smoothing_px, 0.0);
  EXPECT_LT(clean.relative_noise, defaults.speckle_min_relative_noise);

  ApplySpeckle(16.0, 5, &data.target);
  for (size_t s = 0; s < data.sources.size(); ++s) {
    ApplySpeckle(16.0, 6 + s, &data.sources[s].image);
  }
  SolveSummary smoothed, raw;
  const double smoothed_mae = solve(defaults, &smoothed);
  EXPECT_EQ(smoothed.speckle_smoothing_px, defaults.speckle_smoothing_px);
  ElevationSolverOptions off = defaults;
  off.speckle_smoothing_px = 0.0;
  const double raw_mae = solve(off, &raw);
  EXPECT_LT(smoothed_mae, raw_mae);
}

TEST(SpeckleFilterTest, CheckNamesTheField) {
  std::string error;
  ElevationSolverOptions options;
  options.speckle_smoothing_px = -1.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("speckle_smoothing_px"), std::string::npos) << error;
  options = ElevationSolverOptions();
  options.speckle_min_relative_noise = std::nan("");
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("speckle_min_relative_noise"), std::string::npos)
      << error;
}

}  // namespace
}  // namespace fls3d
