#include "solver/smoothness_cost.h"

#include <gtest/gtest.h>

#include <memory>

#include "solver/cost_test_util.h"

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
  EXPECT_TRUE(testing::GradientsMatch(*cost, {a, b}, 1e-8));
}

}  // namespace
}  // namespace fls3d
