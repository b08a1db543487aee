#include "solver/ssim_cost.h"

#include <gtest/gtest.h>

#include <memory>

#include "solver/ssim.h"
#include "test_support/cost_test_util.h"
#include "test_support/test_scene.h"

namespace fls3d {
namespace {

TEST(SsimTest, MatchesTheDefinitionOnAHandComputedCase) {
  const double x[9] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  EXPECT_NEAR(Ssim(x, x, 9), 1.0, 1e-15);
  // y = x / 2: μx = 0.5, μy = 0.25, σx² = 0.0666..., σy² = σx²/4,
  // σxy = σx²/2 (population statistics over 9 values).
  double y[9];
  for (int k = 0; k < 9; ++k) y[k] = x[k] / 2;
  const double vx = 0.6 / 9.0, c1 = kSsimC1, c2 = kSsimC2;
  const double expected = (2 * 0.5 * 0.25 + c1) * (2 * vx / 2 + c2) /
                          ((0.25 + 0.0625 + c1) * (vx + vx / 4 + c2));
  EXPECT_NEAR(Ssim(x, y, 9), expected, 1e-12);
  EXPECT_NEAR(Ssim(y, x, 9), expected, 1e-12);  // symmetric
  EXPECT_LT(expected, 1.0);
}

TEST(SsimCostTest, CostIsHalfOneMinusSsimAndGradientsMatch) {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  const SonarModel sonar(g);
  ElevationProblemData data;
  Image truth;
  Twist roll;
  roll.rotation_rad.x() = DegToRad(6.0);
  test_util::MakePlaneTriplet(sonar, roll, &data, &truth);
  const InverseWarp warp(sonar, data.sources[1].source_from_target);
  std::array<int, 9> rows, cols;
  std::array<double, 9> target;
  std::vector<double> phi;
  for (int m = 0; m < 9; ++m) {
    rows[m] = 30 + m / 3 - 1;
    cols[m] = 15 + m % 3 - 1;
    target[m] = data.target(rows[m], cols[m]);
    phi.push_back(truth(rows[m], cols[m]) + 0.002 * (m - 4));
  }
  const double weight = 0.6;
  std::unique_ptr<ceres::CostFunction> cost(SsimCost::Create(
      &warp, &data.sources[1].image, rows, cols, target, weight));
  std::vector<const double*> params;
  for (const double& p : phi) params.push_back(&p);
  double residual;
  ASSERT_TRUE(cost->Evaluate(params.data(), &residual, nullptr));
  double warped[9];
  for (int m = 0; m < 9; ++m) {
    warp.WarpAndSample(data.sources[1].image, rows[m], cols[m], phi[m],
                       &warped[m]);
  }
  const double ssim = Ssim(target.data(), warped, 9);
  // ½ r² = w (1 - SSIM) / 2 + ε² / 2.
  EXPECT_NEAR(
      0.5 * residual * residual,
      weight * (1 - ssim) / 2 + 0.5 * SsimCost::kEpsilon * SsimCost::kEpsilon,
      1e-12);
  EXPECT_TRUE(test_util::GradientsMatch(*cost, phi, 1e-4));
}

}  // namespace
}  // namespace fls3d
