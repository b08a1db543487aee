#include "solver/robust_l1.h"

#include <ceres/loss_function.h>
#include <gtest/gtest.h>

#include <cmath>

namespace fls3d {
namespace {

TEST(RobustL1Test, CostEqualsScaledSoftLOneLoss) {
  for (const double weight : {0.5, 1.4, 3.0}) {
    for (const double scale : {1e-3, 0.01, 0.2}) {
      const ceres::ScaledLoss loss(new ceres::SoftLOneLoss(scale),
                                   weight / scale, ceres::TAKE_OWNERSHIP);
      for (const double r : {-2.0, -0.05, -1e-4, 0.0, 3e-3, 0.01, 0.7}) {
        double rho[3];
        loss.Evaluate(r * r, rho);
        const double f = RobustL1Residual(r, weight, scale);
        EXPECT_NEAR(0.5 * f * f, 0.5 * rho[0], 1e-12 * (1.0 + rho[0]))
            << weight << " " << scale << " " << r;
        EXPECT_NEAR(RobustL1Cost(r, weight, scale), 0.5 * rho[0],
                    1e-12 * (1.0 + rho[0]));
        EXPECT_GE(f * r, 0.0);  // keeps the sign of r
      }
    }
  }
}

TEST(RobustL1Test, QuadraticBelowTheScaleLinearAbove) {
  const double w = 2.0, a = 0.01;
  // Below: w r² / (2a); above: w |r| - w a.
  EXPECT_NEAR(RobustL1Cost(1e-5, w, a), w * 1e-10 / (2 * a), 1e-14);
  EXPECT_NEAR(RobustL1Cost(5.0, w, a), w * 5.0 - w * a, 1e-4);
}

TEST(RobustL1Test, JetDerivativeMatchesCentralDifferences) {
  using Jet = ceres::Jet<double, 1>;
  const double w = 1.4, a = 0.01;
  for (const double r : {-0.3, -0.01, -1e-3, 0.0, 2e-3, 0.04, 1.0}) {
    const Jet f = RobustL1Residual(Jet(r, 0), w, a);
    const double h = 1e-7;
    const double numeric =
        (RobustL1Residual(r + h, w, a) - RobustL1Residual(r - h, w, a)) /
        (2 * h);
    EXPECT_NEAR(f.v[0], numeric, 1e-5 * (1.0 + std::abs(numeric))) << r;
    EXPECT_TRUE(std::isfinite(f.v[0]));
  }
  // At r = 0 the slope is √(w / a), the quadratic regime's.
  EXPECT_NEAR(RobustL1Residual(Jet(0.0, 0), w, a).v[0], std::sqrt(w / a),
              1e-12);
}

// The reweighted form: the same cost, the cost's exact gradient, and a
// Gauss-Newton step that moves a linear residual to 0 (the exact form's
// lands at -r above the scale).
TEST(RobustL1Test, SplitFormKeepsCostAndGradientAndStepsToTheRoot) {
  using Jet = ceres::Jet<double, 1>;
  for (const double w : {0.5, 1.4}) {
    for (const double a : {1e-3, 0.01}) {
      for (const double r : {-0.3, -0.01, -1e-3, 0.0, 2e-3, 0.04, 1.0}) {
        double constant;
        const Jet moving = RobustL1Split(Jet(r, 0), w, a, &constant);
        EXPECT_NEAR(0.5 * (moving.a * moving.a + constant * constant),
                    RobustL1Cost(r, w, a), 1e-12 * (1.0 + std::abs(r)));
        const double h = 1e-7;
        const double gradient =
            (RobustL1Cost(r + h, w, a) - RobustL1Cost(r - h, w, a)) / (2 * h);
        EXPECT_NEAR(moving.a * moving.v[0], gradient,
                    1e-5 * (1.0 + std::abs(gradient)))
            << r;
        if (r == 0.0) continue;
        // r(x) = 2 (r + x): the step -f₁ / (∂f₁/∂x) reaches the root -r.
        const Jet linear = RobustL1Split(Jet(r, 0) * 2.0, w, a, &constant);
        EXPECT_NEAR(-linear.a / linear.v[0], -r, 1e-12 * (1.0 + std::abs(r)));
        // The exact form's step goes about twice as far above the scale.
        const Jet exact = RobustL1Residual(Jet(r, 0) * 2.0, w, a);
        if (std::abs(r) > 10 * a) {
          EXPECT_GT(std::abs(exact.a / exact.v[0]), 1.5 * std::abs(r)) << r;
        }
      }
    }
  }
}

}  // namespace
}  // namespace fls3d
