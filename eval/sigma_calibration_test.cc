#include "eval/sigma_calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fls3d {
namespace {

// Errors drawn from N(0, σ²) with σ varying over the map: a σ map that is
// the truth's own scale is calibrated; 10 times it is not.
TEST(SigmaCalibrationTest, GaussianErrorsOfTheStatedScaleAreCalibrated) {
  const int rows = 200, cols = 100;
  Image estimate(rows, cols, 0.0f), truth(rows, cols, 0.0f),
      sigma(rows, cols, 0.0f), sigma_10(rows, cols, 0.0f);
  std::mt19937 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double s = 1e-3 * std::pow(10.0, 2.0 * i / rows);  // 1e-3..1e-1
      sigma(i, j) = static_cast<float>(s);
      sigma_10(i, j) = static_cast<float>(10.0 * s);
      estimate(i, j) = static_cast<float>(s * normal(random));
    }
  }
  truth(0, 0) = std::nanf("");  // left out
  const SigmaCalibration c = CalibrateSigma(estimate, truth, sigma, 4);
  EXPECT_EQ(c.num_pixels, rows * cols - 1);
  EXPECT_NEAR(c.within_1_sigma, 0.683, 0.02);
  EXPECT_NEAR(c.within_2_sigma, 0.954, 0.01);
  EXPECT_NEAR(c.rms_z, 1.0, 0.03);
  // median |N(0, 1)| = 0.674, but σ varies, so only roughly.
  EXPECT_GT(c.median_sigma_over_abs_error, 1.0);
  EXPECT_LT(c.median_sigma_over_abs_error, 2.5);
  ASSERT_EQ(c.bands.size(), 4u);
  for (size_t b = 0; b < c.bands.size(); ++b) {
    EXPECT_NEAR(c.bands[b].rms_error_rad / c.bands[b].rms_sigma_rad, 1.0, 0.1);
    EXPECT_NEAR(c.bands[b].median_sigma_over_abs_error, 1.0 / 0.674, 0.25);
    if (b > 0) {
      EXPECT_GE(c.bands[b].sigma_lo_rad, c.bands[b - 1].sigma_hi_rad);
    }
  }
  const SigmaCalibration wide = CalibrateSigma(estimate, truth, sigma_10, 4);
  EXPECT_NEAR(wide.rms_z, 0.1, 0.005);
  EXPECT_GT(wide.within_2_sigma, 0.999);
}

TEST(SigmaCalibrationTest, NoUsablePixelGivesZeros) {
  Image estimate(2, 2, 0.0f), truth(2, 2, std::nanf("")), sigma(2, 2, 1.0f);
  const SigmaCalibration c = CalibrateSigma(estimate, truth, sigma);
  EXPECT_EQ(c.num_pixels, 0);
  EXPECT_TRUE(c.bands.empty());
  EXPECT_EQ(c.within_2_sigma, 0.0);
}

}  // namespace
}  // namespace fls3d
