#include "solver/photometric_cost.h"

#include <gtest/gtest.h>

#include <memory>

#include "test_support/cost_test_util.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

TEST(PhotometricCostTest, ResidualIsTargetMinusWarpedSource) {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  const SonarModel sonar(g);
  ElevationProblemData data;
  Image truth;
  Twist roll;
  roll.rotation_rad.x() = DegToRad(6.0);
  test_util::MakePlaneTriplet(sonar, roll, &data, &truth);
  const InverseWarp warp(sonar, data.sources[0].source_from_target);
  int checked = 0;
  double at_truth = 0.0, off_truth = 0.0;
  for (int i = 8; i < 56; i += 9) {
    for (int j = 5; j < 27; j += 7) {
      const double phi = truth(i, j);
      if (!std::isfinite(phi)) continue;
      std::unique_ptr<ceres::CostFunction> cost(PhotometricCost::Create(
          &warp, &data.sources[0].image, i, j, data.target(i, j)));
      // At the true elevation the residual is the resampling error only.
      const double* params[] = {&phi};
      double residual;
      ASSERT_TRUE(cost->Evaluate(params, &residual, nullptr));
      double sampled;
      warp.WarpAndSample(data.sources[0].image, i, j, phi, &sampled);
      EXPECT_DOUBLE_EQ(residual, data.target(i, j) - sampled);
      at_truth += std::abs(residual);
      const double wrong = phi + 0.03;
      const double* wrong_params[] = {&wrong};
      double wrong_residual;
      ASSERT_TRUE(cost->Evaluate(wrong_params, &wrong_residual, nullptr));
      off_truth += std::abs(wrong_residual);
      EXPECT_TRUE(test_util::GradientsMatch(*cost, {phi + 0.0013}, 1e-5));
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
  // The true elevation explains the source far better than a wrong one.
  EXPECT_LT(at_truth, 0.5 * off_truth);
}

}  // namespace
}  // namespace fls3d
