#include "io/triplet_problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/motion_block.h"

namespace fls3d {
namespace {

FramePose WithSigma(double rot_rad, double trans_m) {
  FramePose frame;
  frame.name = "f";
  frame.rot_sigma_rad = rot_rad;
  frame.trans_sigma_m = trans_m;
  return frame;
}

TEST(MotionPriorSigmaTest, CombinesTheTwoPosesIndependently) {
  const Eigen::Matrix<double, 6, 1> sigma =
      MotionPriorSigma(WithSigma(0.003, 0.004), WithSigma(0.004, 0.003));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(sigma[k], 0.005, 1e-15);
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(sigma[k], 0.005, 1e-15);
}

TEST(MotionPriorSigmaTest, WithoutSigmaTheOptionsDecide) {
  EXPECT_TRUE(
      MotionPriorSigma(WithSigma(0, 0), WithSigma(0.004, 0.003)).isZero());
  EXPECT_TRUE(
      MotionPriorSigma(WithSigma(0.004, 0.003), WithSigma(0, 0)).isZero());
}

// The combination is what a perturbation of both world_from_sonar poses by
// independent per-axis errors does to source_from_target (to first order),
// measured by Monte Carlo against the prior's own error (motion_block.h).
TEST(MotionPriorSigmaTest, MatchesPerturbedPoses) {
  const Rigid3d world_from_target(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX())),
      Eigen::Vector3d(0.02, 0.0, 0.01));
  const Rigid3d world_from_source;  // identity: the target moved
  const double rot = 0.3 * M_PI / 180.0, trans = 0.005;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  auto perturb = [&](const Rigid3d& pose) {
    Eigen::Vector3d w, t;
    for (int k = 0; k < 3; ++k) {
      w[k] = rot * normal(rng);
      t[k] = trans * normal(rng);
    }
    return pose * RigidFromRotationVector(w, t);
  };
  const Rigid3d exact = SourceFromTarget(world_from_source, world_from_target);
  Eigen::Matrix<double, 6, 1> sum_squares = Eigen::Matrix<double, 6, 1>::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Rigid3d noisy = SourceFromTarget(perturb(world_from_source),
                                           perturb(world_from_target));
    sum_squares += MotionDifference(noisy, exact).cwiseAbs2();
  }
  const Eigen::Matrix<double, 6, 1> sigma =
      MotionPriorSigma(WithSigma(rot, trans), WithSigma(rot, trans));
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(std::sqrt(sum_squares[k] / n) / sigma[k], 1.0, 0.03) << k;
  }
}

}  // namespace
}  // namespace fls3d
