#include "solver/smoothness_cost.h"

#include <gtest/gtest.h>

#include <memory>

#include "test_support/cost_test_util.h"

namespace fls3d {
namespace {

TEST(SmoothnessCostTest, WeightedDifferenceAndGradients) {
  EXPECT_DOUBLE_EQ(SmoothnessCost::EdgeWeight(0.2, 0.2), 1.0);
  EXPECT_NEAR(SmoothnessCost::EdgeWeight(0.1, 0.6), std::exp(-0.5), 1e-15);
  EXPECT_NEAR(SmoothnessCost::EdgeWeight(0.6, 0.1), std::exp(-0.5), 1e-15);
  std::unique_ptr<ceres::CostFunction> cost(SmoothnessCost::Create(0.7));
  const double a = 0.05, b = -0.02;
  const double* params[] = {&a, &b};
  double residual;
  ASSERT_TRUE(cost->Evaluate(params, &residual, nullptr));
  EXPECT_NEAR(residual, 0.7 * 0.07, 1e-15);
  EXPECT_TRUE(test_util::GradientsMatch(*cost, {a, b}, 1e-8));
}

// The stencil block's residuals are the robust L1 of the pairwise costs, so
// its cost equals the pair blocks' with the ScaledLoss(SoftLOne) they use.
TEST(SmoothnessCostTest, StencilIsTheRobustL1OfThePairs) {
  const double p = 0.05, a = -0.02, b = 0.051;
  const std::array<double, 2> w = {0.7, 0.3};
  std::unique_ptr<ceres::CostFunction> two(
      SmoothnessStencilCost<2>::Create(w, 1.0, 4e-3));
  const double* params[] = {&p, &a, &b};
  double r[2];
  ASSERT_TRUE(two->Evaluate(params, r, nullptr));
  EXPECT_NEAR(0.5 * r[0] * r[0], RobustL1Cost(0.7 * (p - a), 1.0, 4e-3), 1e-15);
  EXPECT_NEAR(0.5 * r[1] * r[1], RobustL1Cost(0.3 * (p - b), 1.0, 4e-3), 1e-15);
  EXPECT_TRUE(test_util::GradientsMatch(*two, {p, a, b}, 1e-7));
  std::unique_ptr<ceres::CostFunction> one(
      SmoothnessStencilCost<1>::Create({0.9}, 2.0, 4e-3));
  ASSERT_TRUE(one->Evaluate(params, r, nullptr));
  EXPECT_NEAR(0.5 * r[0] * r[0], RobustL1Cost(0.9 * (p - a), 2.0, 4e-3), 1e-15);
  EXPECT_TRUE(test_util::GradientsMatch(*one, {p, a}, 1e-7));
}

}  // namespace
}  // namespace fls3d
