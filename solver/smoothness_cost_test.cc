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

// The edge block's residual is the robust L1 of the pairwise cost, so its
// cost equals the pair block's with the ScaledLoss(SoftLOne) that one uses.
TEST(SmoothnessCostTest, EdgeIsTheRobustL1OfThePair) {
  const double p = 0.05, a = -0.02, b = 0.051;
  const double* params[] = {&p, &a};
  const double* params_b[] = {&p, &b};
  double r = 0.0;
  std::unique_ptr<ceres::CostFunction> edge(
      SmoothnessEdgeCost::Create(0.7, 1.0, 4e-3));
  ASSERT_TRUE(edge->Evaluate(params, &r, nullptr));
  EXPECT_NEAR(0.5 * r * r, RobustL1Cost(0.7 * (p - a), 1.0, 4e-3), 1e-15);
  EXPECT_TRUE(test_util::GradientsMatch(*edge, {p, a}, 1e-7));
  std::unique_ptr<ceres::CostFunction> other(
      SmoothnessEdgeCost::Create(0.3, 1.0, 4e-3));
  ASSERT_TRUE(other->Evaluate(params_b, &r, nullptr));
  EXPECT_NEAR(0.5 * r * r, RobustL1Cost(0.3 * (p - b), 1.0, 4e-3), 1e-15);
  EXPECT_TRUE(test_util::GradientsMatch(*other, {p, b}, 1e-7));
  std::unique_ptr<ceres::CostFunction> heavier(
      SmoothnessEdgeCost::Create(0.9, 2.0, 4e-3));
  ASSERT_TRUE(heavier->Evaluate(params, &r, nullptr));
  EXPECT_NEAR(0.5 * r * r, RobustL1Cost(0.9 * (p - a), 2.0, 4e-3), 1e-15);
  EXPECT_TRUE(test_util::GradientsMatch(*heavier, {p, a}, 1e-7));
}

// The reweighted edge (the solver's steps): the exact edge's cost and
// gradient Jᵀr at every point, from two residuals.
TEST(SmoothnessCostTest, ReweightedEdgeHasTheSameCostAndGradient) {
  std::unique_ptr<ceres::CostFunction> exact(
      SmoothnessEdgeCost::Create(0.7, 1.5, 4e-3));
  std::unique_ptr<ceres::CostFunction> split(
      SmoothnessEdgeCost::Create(0.7, 1.5, 4e-3, /*reweighted=*/true));
  ASSERT_EQ(split->num_residuals(), 2);
  for (const double b : {-0.06, 0.049, 0.05, 0.0502, 0.09}) {
    const double a = 0.05;
    const double* params[] = {&a, &b};
    double r1, ja[1], jb[1];
    double* j1[] = {ja, jb};
    ASSERT_TRUE(exact->Evaluate(params, &r1, j1));
    double r2[2], ja2[2], jb2[2];
    double* j2[] = {ja2, jb2};
    ASSERT_TRUE(split->Evaluate(params, r2, j2));
    EXPECT_NEAR(0.5 * (r2[0] * r2[0] + r2[1] * r2[1]), 0.5 * r1 * r1, 1e-14);
    EXPECT_NEAR(r2[0] * ja2[0] + r2[1] * ja2[1], r1 * ja[0], 1e-10) << b;
    EXPECT_NEAR(r2[0] * jb2[0] + r2[1] * jb2[1], r1 * jb[0], 1e-10) << b;
    EXPECT_EQ(ja2[1], 0.0);  // the constant part
  }
}

}  // namespace
}  // namespace fls3d
