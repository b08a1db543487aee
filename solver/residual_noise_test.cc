#include "solver/residual_noise.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "solver/elevation_objective.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

// Noise of σ_n on the target alone, measured at the truth: the residuals'
// robust scale is σ_n, white noise is uncorrelated (F = 1 at every block
// size), and noise shared by row pairs is correlated along rows.
class ResidualNoiseTest : public ::testing::Test {
 protected:
  ResidualNoise Measure(double sigma, bool pairs_of_rows) {
    SonarGeometry g;
    g.num_range_bins = 128;
    g.num_beams = 64;
    sonar_ = std::make_unique<SonarModel>(g);
    Image truth;
    Twist roll;
    roll.rotation_rad.x() = DegToRad(8.0);
    test_util::MakePlaneTriplet(*sonar_, roll, &data_, &truth);
    std::mt19937 random(5);
    std::normal_distribution<double> normal(0.0, sigma);
    for (int i = 0; i < data_.target.rows(); i += 2) {
      for (int j = 0; j < data_.target.cols(); ++j) {
        const double a = normal(random), b = normal(random);
        data_.target(i, j) += static_cast<float>(a);
        if (i + 1 < data_.target.rows()) {
          data_.target(i + 1, j) += static_cast<float>(pairs_of_rows ? a : b);
        }
      }
    }
    UnknownIndex index;
    std::vector<double> phi;
    test_util::UnknownsAtTruth(data_, truth, &index, &phi);
    ElevationObjective objective(ElevationSolverOptions(), data_, index, phi);
    objective.cache().Update();
    ResidualNoise noise;
    MeasureResidualNoise(data_, index, phi, objective.cache(), &noise);
    return noise;
  }
  std::unique_ptr<SonarModel> sonar_;
  ElevationProblemData data_;
};

TEST_F(ResidualNoiseTest, WhiteNoiseHasItsScaleAndNoCorrelation) {
  const ResidualNoise noise = Measure(0.05, false);
  ASSERT_EQ(noise.scale.size(), 2u);
  for (int s = 0; s < 2; ++s) {
    EXPECT_GT(noise.num_seen[s], 3000);
    EXPECT_NEAR(noise.scale[s], 0.05, 0.005) << s;
    // Gaussian: 1 / (4 f(0)²) with f from the share within ±1/2 is 1.70.
    EXPECT_NEAR(noise.l1_variance_factor[s], 1.70, 0.1) << s;
  }
  EXPECT_LT(std::abs(noise.correlation[0]), 0.1);
  EXPECT_LT(std::abs(noise.correlation[1]), 0.1);
  ASSERT_GE(noise.score_inflation.size(), 5u);
  for (double f : noise.score_inflation) EXPECT_NEAR(f, 1.0, 0.3);
  EXPECT_NEAR(PoolingInflation(noise, 256.0), 1.0, 0.3);
  // Information: Σ g² / σ², positive where a source sees the pixel.
  int informed = 0;
  for (double h : noise.information) informed += h > 0.0;
  EXPECT_GT(informed, noise.num_seen[0] / 2);
}

TEST_F(ResidualNoiseTest, NoiseSharedByRowPairsIsCorrelatedAlongRows) {
  const ResidualNoise noise = Measure(0.05, true);
  // Half the row neighbours share their noise: ρ ≈ 0.5 along rows, 0 along
  // columns; 2x2 blocks pool two independent values, not four: F ≈ 2.
  EXPECT_NEAR(noise.correlation[0], 0.5, 0.1);
  EXPECT_LT(std::abs(noise.correlation[1]), 0.1);
  ASSERT_GE(noise.score_inflation.size(), 3u);
  EXPECT_NEAR(noise.score_inflation[0], 1.0, 1e-9);
  EXPECT_NEAR(noise.score_inflation[1], 2.0, 0.4);
  EXPECT_NEAR(noise.score_inflation[2], 2.0, 0.5);
  // Interpolated: √N = 2 gives F(2); the clamp keeps F in [1, N].
  EXPECT_NEAR(PoolingInflation(noise, 4.0), noise.score_inflation[1], 1e-9);
  EXPECT_EQ(PoolingInflation(noise, 1.0), 1.0);
}

}  // namespace
}  // namespace fls3d
