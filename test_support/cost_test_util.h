// Test-only: gradient checks of cost functions with ceres::GradientChecker.
#ifndef FLS3D_TEST_SUPPORT_COST_TEST_UTIL_H_
#define FLS3D_TEST_SUPPORT_COST_TEST_UTIL_H_

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <vector>

namespace fls3d {
namespace test_util {

// Asserts that the cost function's Jacobians match central differences at
// `parameters` (one scalar per parameter block) to `precision`.
inline ::testing::AssertionResult GradientsMatch(
    const ceres::CostFunction& cost, std::vector<double> parameters,
    double precision) {
  std::vector<const double*> blocks;
  for (const double& p : parameters) blocks.push_back(&p);
  // GradientChecker differentiates with Ridders' method; its default first
  // step (1e-2 relative) spans several bilinear cells, whose kinks spoil the
  // extrapolation. Start within a cell.
  ceres::NumericDiffOptions options;
  options.ridders_relative_initial_step_size = 1e-6;
  options.max_num_ridders_extrapolations = 4;
  const ceres::GradientChecker checker(
      &cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr),
      options);
  ceres::GradientChecker::ProbeResults results;
  if (checker.Probe(blocks.data(), precision, &results)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << results.error_log;
}

}  // namespace test_util
}  // namespace fls3d

#endif  // FLS3D_TEST_SUPPORT_COST_TEST_UTIL_H_
