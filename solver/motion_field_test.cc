#include "solver/motion_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "solver/sonar_model.h"

namespace fls3d {
namespace {

Twist Make(double tx, double ty, double tz, double wx_deg, double wy_deg,
           double wz_deg) {
  Twist t;
  t.translation_m = Eigen::Vector3d(tx, ty, tz);
  t.rotation_rad =
      Eigen::Vector3d(DegToRad(wx_deg), DegToRad(wy_deg), DegToRad(wz_deg));
  return t;
}

// The image position s = (r cosθ, r sinθ) of a sonar-frame point (Eq. 4-5).
Eigen::Vector2d ImagePosition(const Eigen::Vector3d& p) {
  double r, theta, phi;
  PolarFromPoint(p, &r, &theta, &phi);
  return Eigen::Vector2d(r * std::cos(theta), r * std::sin(theta));
}

// Fig. 4 of the paper: r = 3.5 m, φ = 3.5°, θ over [-15°, 15°].
TEST(MotionFieldTest, ReproducesFigure4) {
  const double r = 3.5, phi = DegToRad(3.5);
  // The headline number: ωx = 10° moves a pixel at θ = 0 by -0.0374 m in y.
  EXPECT_NEAR(MotionFieldExact(r, 0.0, phi, Make(0, 0, 0, 10, 0, 0)).y(),
              -0.0374, 5e-5);
  for (double deg = -15.0; deg <= 15.0; deg += 1.0) {
    const double theta = DegToRad(deg);
    const double w = DegToRad(10.0);
    // (a) Eq. 12.
    const Eigen::Vector2d a =
        MotionFieldExact(r, theta, phi, Make(0, 0, 0, 10, 0, 0));
    EXPECT_NEAR(a.x(),
                r * w * std::tan(phi) * std::cos(theta) * std::sin(theta),
                1e-12);
    EXPECT_NEAR(a.y(), -r * w * std::tan(phi) * std::pow(std::cos(theta), 2),
                1e-12);
    // (b) Eq. 13.
    const Eigen::Vector2d b =
        MotionFieldExact(r, theta, phi, Make(0, 0, 0, 0, 10, 0));
    EXPECT_NEAR(b.x(), r * w * std::tan(phi) * std::pow(std::sin(theta), 2),
                1e-12);
    EXPECT_NEAR(b.y(),
                -r * w * std::tan(phi) * std::cos(theta) * std::sin(theta),
                1e-12);
    // (c) Eq. 14 with tz = 0.1745 m.
    const Eigen::Vector2d c =
        MotionFieldExact(r, theta, phi, Make(0, 0, 0.1745, 0, 0, 0));
    EXPECT_NEAR(c.x(), -0.1745 * std::sin(phi) * std::cos(theta), 1e-12);
    EXPECT_NEAR(c.y(), -0.1745 * std::sin(phi) * std::sin(theta), 1e-12);
  }
  // Fig. 4's message in numbers: at θ = 0 the ωx shift (37 mm) exceeds the
  // ARIS 3000 range resolution ρ = 3 mm tenfold, the ωy shift is zero.
  EXPECT_NEAR(MotionFieldExact(r, 0.0, phi, Make(0, 0, 0, 0, 10, 0)).norm(),
              0.0, 1e-15);
}

TEST(MotionFieldTest, HorizontalMotionsAreIndependentOfElevation) {
  // Eq. 11: t_x, t_y and ω_z give a displacement independent of φ (Eq. 10).
  for (const Twist& twist : {Make(0.1, 0, 0, 0, 0, 0), Make(0, 0.1, 0, 0, 0, 0),
                             Make(0, 0, 0, 0, 0, 8)}) {
    for (double theta : {-0.2, 0.0, 0.25}) {
      const Eigen::Vector2d ref = MotionFieldApprox(3.0, theta, 0.0, twist);
      for (double phi : {-0.12, -0.05, 0.06, 0.12}) {
        EXPECT_NEAR((MotionFieldApprox(3.0, theta, phi, twist) - ref).norm(), 0,
                    1e-15);
      }
      EXPECT_NEAR(
          MotionFieldElevationSensitivity(3.0, theta, 0.0, twist).norm(), 0,
          1e-12);
    }
  }
  // ω_x and t_z do depend on φ at φ = 0.
  EXPECT_GT(
      MotionFieldElevationSensitivity(3.0, 0.1, 0.0, Make(0, 0, 0, 10, 0, 0))
          .norm(),
      0.1);
  EXPECT_GT(
      MotionFieldElevationSensitivity(3.0, 0.1, 0.0, Make(0, 0, 0.1, 0, 0, 0))
          .norm(),
      0.09);
}

TEST(MotionFieldTest, SensitivityIsTheDerivativeOfEq9) {
  const Twist twist = Make(0.05, -0.03, 0.08, 6, -2, 3);
  const double h = 1e-6;
  for (double phi : {-0.1, 0.0, 0.07}) {
    const Eigen::Vector2d fd = (MotionFieldExact(3.0, 0.2, phi + h, twist) -
                                MotionFieldExact(3.0, 0.2, phi - h, twist)) /
                               (2 * h);
    EXPECT_NEAR(
        (MotionFieldElevationSensitivity(3.0, 0.2, phi, twist) - fd).norm(), 0,
        1e-7);
  }
}

// Eq. 9 is the first-order motion of the projection of a moved point: check
// it against central differences of the real projection of
// p_s = source_from_target(h) p_t over random pixels, elevations and twists.
TEST(MotionFieldTest, Eq9MatchesFiniteDifferencesOfTheProjection) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double h = 1e-5;
  for (int k = 0; k < 200; ++k) {
    const double r = 2.0 + 8.0 * std::abs(u(rng));
    const double theta = DegToRad(15.0) * u(rng);
    const double phi = DegToRad(7.0) * u(rng);
    Twist twist;
    twist.translation_m = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1;
    twist.rotation_rad = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2;
    const Eigen::Vector3d p = PointFromPolar(r, theta, phi);
    const Eigen::Vector2d fd =
        (ImagePosition(SourceFromTargetOfTwist(twist, h) * p) -
         ImagePosition(SourceFromTargetOfTwist(twist, -h) * p)) /
        (2 * h);
    const Eigen::Vector2d eq9 = MotionFieldExact(r, theta, phi, twist);
    ASSERT_NEAR((eq9 - fd).norm(), 0.0, 1e-7 * (1.0 + fd.norm())) << k;
  }
}

// Eq. 10 drops 1/cosφ - 1 (<= 0.0075 at 7°) and sinφ tanφ (<= 0.015) from
// the translation terms; the rotation and t_z terms are kept exactly. So
// |Eq. 9 - Eq. 10| <= (1/cos7° - 1)|t| + 0.015 (|t_x| + |t_y|) per axis.
TEST(MotionFieldTest, Eq10ApproximatesEq9WithinThePapersBound) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a = DegToRad(7.0);
  const double bound_factor =
      (1.0 / std::cos(a) - 1.0) + std::sin(a) * std::tan(a);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    const double r = 2.0 + 20.0 * std::abs(u(rng));
    const double theta = DegToRad(15.0) * u(rng);
    const double phi = a * u(rng);
    Twist twist;
    twist.translation_m = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.12;
    twist.rotation_rad = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.17;
    const Eigen::Vector2d d = MotionFieldExact(r, theta, phi, twist) -
                              MotionFieldApprox(r, theta, phi, twist);
    const double t_xy =
        std::abs(twist.translation_m.x()) + std::abs(twist.translation_m.y());
    ASSERT_LE(d.cwiseAbs().maxCoeff(), bound_factor * t_xy + 1e-15) << k;
    worst = std::max(worst, d.cwiseAbs().maxCoeff() / t_xy);
  }
  EXPECT_GT(worst, 0.0);
  // The dropped terms are really there: at θ = 0, pure t_x, the difference
  // is t_x (1 - 1/cosφ + sinφ tanφ), about 0.75 % of t_x at φ = 7°.
  const Twist tx = Make(0.1, 0, 0, 0, 0, 0);
  EXPECT_NEAR(
      MotionFieldExact(3, 0, a, tx).x() - MotionFieldApprox(3, 0, a, tx).x(),
      0.1 * (1 - 1 / std::cos(a) + std::sin(a) * std::tan(a)), 1e-15);
  // Rotations and t_z alone: Eq. 10 is Eq. 9.
  const Twist rot = Make(0, 0, 0.1, 7, -3, 5);
  EXPECT_NEAR(
      (MotionFieldExact(3, 0.2, 0.1, rot) - MotionFieldApprox(3, 0.2, 0.1, rot))
          .norm(),
      0.0, 1e-15);
}

TEST(MotionFieldTest, TwistRoundTripsThroughSourceFromTarget) {
  const Twist twist = Make(0.1, -0.05, 0.02, 5, 3, -4);
  const Twist back = TwistFromSourceFromTarget(SourceFromTargetOfTwist(twist));
  EXPECT_NEAR((back.rotation_rad - twist.rotation_rad).norm(), 0.0, 1e-14);
  EXPECT_NEAR((back.translation_m - twist.translation_m).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace fls3d
