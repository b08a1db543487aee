#include "solver/motion_observability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace fls3d {
namespace {

Twist Translation(double tx, double ty, double tz) {
  Twist t;
  t.translation_m = Eigen::Vector3d(tx, ty, tz);
  return t;
}

Twist RotationDeg(double wx, double wy, double wz) {
  Twist t;
  t.rotation_rad = Eigen::Vector3d(DegToRad(wx), DegToRad(wy), DegToRad(wz));
  return t;
}

MotionObservability Analyze(const SonarModel& sonar, const Twist& twist,
                            const MotionObservabilityOptions& options = {}) {
  MotionObservability result;
  std::string error;
  EXPECT_TRUE(
      AnalyzeMotionObservability(sonar, twist, options, &result, &error))
      << error;
  return result;
}

// Fig. 4(a) of the paper: r = 3.5 m, φ = 3.5°, ω_x = 10°. Eq. 12 gives
// dy_s/dt = −r ω_x tanφ cos²θ (−0.0374 m at θ = 0) and dx_s/dt =
// r ω_x tanφ cosθ sinθ, so ∂/∂φ = (r ω_x cosθ sinθ, −r ω_x cos²θ) / cos²φ:
// −0.613 m per rad on the boresight. Radially that is 0, tangentially
// −r ω_x cosθ / cos²φ, i.e. −ω_x cosθ / (cos²φ Δθ) beams per rad.
TEST(MotionObservabilityTest, OmegaXSensitivityMatchesFigure4Numbers) {
  const SonarModel sonar{SonarGeometry()};
  const double r = 3.5, phi = DegToRad(3.5), wx = DegToRad(10.0);
  const Twist twist = RotationDeg(10, 0, 0);
  const double cos2_phi = std::cos(phi) * std::cos(phi);
  EXPECT_NEAR(MotionFieldExact(r, 0.0, phi, twist).y(), -0.0374, 5e-5);
  EXPECT_NEAR(MotionFieldElevationSensitivity(r, 0.0, phi, twist).y(), -0.6131,
              1e-4);
  const double dtheta = DegToRad(30.0 / 128);
  for (double theta_deg : {-14.0, -7.5, 0.0, 3.0, 11.0}) {
    const double theta = DegToRad(theta_deg);
    const Eigen::Vector2d d_xy =
        MotionFieldElevationSensitivity(r, theta, phi, twist);
    EXPECT_NEAR(d_xy.x(), r * wx * std::cos(theta) * std::sin(theta) / cos2_phi,
                1e-12);
    EXPECT_NEAR(d_xy.y(),
                -r * wx * std::cos(theta) * std::cos(theta) / cos2_phi, 1e-12);
    const Eigen::Vector2d px =
        ElevationSensitivityPx(sonar, twist, r, theta, phi);
    EXPECT_NEAR(px.x(), 0.0, 1e-9) << theta_deg;  // no range component
    EXPECT_NEAR(px.y(), -wx * std::cos(theta) / (cos2_phi * dtheta), 1e-9)
        << theta_deg;
  }
  // On the boresight: −42.8 beams per rad; × the 14° aperture ≈ 10.5 px.
  EXPECT_NEAR(ElevationSensitivityPx(sonar, twist, r, 0.0, phi).y(), -42.83,
              0.01);
}

// Eq. 14: t_z moves pixels radially by −t_z sinφ: −t_z cosφ / Δr bins per rad.
TEST(MotionObservabilityTest, TzSensitivityIsRadial) {
  const SonarModel sonar{SonarGeometry()};
  const Twist twist = Translation(0, 0, 0.1);
  for (double phi_deg : {-6.0, 0.0, 3.5}) {
    const double phi = DegToRad(phi_deg);
    const Eigen::Vector2d px =
        ElevationSensitivityPx(sonar, twist, 2.7, DegToRad(8.0), phi);
    EXPECT_NEAR(px.x(), -0.1 * std::cos(phi) / sonar.range_resolution_m(),
                1e-9);
    EXPECT_NEAR(px.y(), 0.0, 1e-9);
  }
}

// The exact Eq. 9 leaves t_x a radial rate −t_x cosφ cosθ: an even-in-φ
// dependence, t_x sinφ cosθ / Δr bins per rad, that the aperture
// displacement averages out exactly and the local sensitivity still shows.
TEST(MotionObservabilityTest, TxKeepsOnlyAnEvenElevationDependence) {
  const SonarModel sonar{SonarGeometry()};
  const Twist twist = Translation(0.12, 0, 0);
  const double theta = DegToRad(-9.0), phi = DegToRad(6.0);
  const Eigen::Vector2d px =
      ElevationSensitivityPx(sonar, twist, 3.1, theta, phi);
  EXPECT_NEAR(
      px.x(),
      0.12 * std::sin(phi) * std::cos(theta) / sonar.range_resolution_m(),
      1e-9);
  EXPECT_GT(std::abs(px.x()), 1.0);
  const MotionObservability result = Analyze(sonar, twist);
  EXPECT_LT(result.motion.max_px, 1e-9);
  EXPECT_GT(result.motion.local_max_px, 0.5);  // 1.2 px at the aperture edge
  EXPECT_EQ(result.motion.verdict, MotionVerdict::kDegenerate);
}

// Section III: t_x, t_y, ω_z degenerate; ω_y weak; ω_x, t_z effective, at
// both ends of the Table I / datasets/recipes magnitudes (t: 8-12 cm; ω_x,
// ω_z: 5-10°; ω_y: 2-4°), both signs.
TEST(MotionObservabilityTest, BasicMotionsGetThePapersVerdicts) {
  const SonarModel sonar{SonarGeometry()};
  struct Case {
    const char* name;
    Twist twist;
    MotionVerdict verdict;
    int dominant;
  };
  std::vector<Case> cases;
  for (double sign : {1.0, -1.0}) {
    for (double t : {0.08, 0.12}) {
      cases.push_back(
          {"tx", Translation(sign * t, 0, 0), MotionVerdict::kDegenerate, -1});
      cases.push_back(
          {"ty", Translation(0, sign * t, 0), MotionVerdict::kDegenerate, -1});
      cases.push_back(
          {"tz", Translation(0, 0, sign * t), MotionVerdict::kEffective, 2});
    }
    for (double w : {5.0, 10.0}) {
      cases.push_back(
          {"wx", RotationDeg(sign * w, 0, 0), MotionVerdict::kEffective, 3});
      cases.push_back(
          {"wz", RotationDeg(0, 0, sign * w), MotionVerdict::kDegenerate, -1});
    }
    for (double w : {2.0, 4.0}) {
      cases.push_back(
          {"wy", RotationDeg(0, sign * w, 0), MotionVerdict::kWeak, 4});
    }
  }
  // Few samples keep the 24 cases fast (the verdicts hold at any density).
  MotionObservabilityOptions coarse;
  coarse.range_samples = 4;
  coarse.azimuth_samples = 32;
  coarse.elevation_samples = 8;
  for (const Case& c : cases) {
    const MotionObservability result = Analyze(sonar, c.twist, coarse);
    const std::string what =
        std::string(c.name) + " " +
        std::to_string(c.twist.translation_m.norm()) + " m " +
        std::to_string(c.twist.rotation_rad.norm()) + " rad: median " +
        std::to_string(result.motion.median_px) + " px";
    EXPECT_EQ(result.motion.verdict, c.verdict) << what;
    EXPECT_EQ(result.dominant_component, c.dominant) << what;
    EXPECT_STREQ(TwistComponentName(result.dominant_component),
                 c.dominant < 0 ? "none" : c.name);
  }
  // The worked magnitudes of the header comment.
  EXPECT_NEAR(Analyze(sonar, RotationDeg(5, 0, 0)).motion.max_px, 5.24, 0.01);
  EXPECT_NEAR(Analyze(sonar, Translation(0, 0, 0.08)).motion.median_px, 6.50,
              0.02);
  const MotionObservability wy = Analyze(sonar, RotationDeg(0, 2, 0));
  EXPECT_LT(wy.motion.p10_px, 0.1);  // zero on the boresight
  EXPECT_NEAR(wy.motion.max_px, 2.09 * std::sin(DegToRad(15.0)), 0.02);
  EXPECT_NEAR(wy.motion.median_beam_px, wy.motion.median_px, 1e-12);
  EXPECT_NEAR(wy.motion.median_range_px, 0.0, 1e-12);
}

// Mixed motions: the verdict follows the observable part and the dominant
// component names it, with every component summarized alone.
TEST(MotionObservabilityTest, MixedMotionReportsComponents) {
  const SonarModel sonar{SonarGeometry()};
  Twist twist = Translation(0.1, -0.05, 0.0);
  twist.rotation_rad = Eigen::Vector3d(DegToRad(7), DegToRad(3), DegToRad(8));
  const MotionObservability result = Analyze(sonar, twist);
  EXPECT_EQ(result.motion.verdict, MotionVerdict::kEffective);
  EXPECT_EQ(result.dominant_component, 3);
  EXPECT_EQ(result.components[0].verdict, MotionVerdict::kDegenerate);
  EXPECT_EQ(result.components[1].verdict, MotionVerdict::kDegenerate);
  EXPECT_EQ(result.components[2].verdict, MotionVerdict::kDegenerate);  // 0
  EXPECT_EQ(result.components[3].verdict, MotionVerdict::kEffective);
  EXPECT_EQ(result.components[4].verdict, MotionVerdict::kWeak);
  EXPECT_EQ(result.components[5].verdict, MotionVerdict::kDegenerate);
  // Eq. 9 is linear in the twist: the signed displacements add.
  const double r = 3.0, theta = DegToRad(12.0);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int c = 0; c < kNumTwistComponents; ++c) {
    sum +=
        ApertureDisplacementPx(sonar, TwistComponent(twist, c), r, theta, 14);
  }
  EXPECT_LT((sum - ApertureDisplacementPx(sonar, twist, r, theta, 14)).norm(),
            1e-9);
}

// The verdict flips where the thresholds say. t_z displaces every pixel by
// the same D = |t_z| mean(cosφ) aperture / Δr, so its edges are exact.
TEST(MotionObservabilityTest, VerdictThresholdEdges) {
  MotionObservabilityOptions options;
  EXPECT_EQ(VerdictOfDisplacement(0.0, 0.0999, options),
            MotionVerdict::kDegenerate);
  EXPECT_EQ(VerdictOfDisplacement(0.0, 0.1, options), MotionVerdict::kWeak);
  EXPECT_EQ(VerdictOfDisplacement(0.999, 5.0, options), MotionVerdict::kWeak);
  EXPECT_EQ(VerdictOfDisplacement(1.0, 5.0, options),
            MotionVerdict::kEffective);

  const SonarModel sonar{SonarGeometry()};
  options.range_samples = 4;  // t_z's D is the same everywhere
  options.azimuth_samples = 8;
  const int n = options.elevation_samples;
  double mean_cos = 0.0;
  for (int k = 0; k < n; ++k) {
    mean_cos += std::cos(-sonar.max_elevation_rad() +
                         (k + 0.5) * 2 * sonar.max_elevation_rad() / n);
  }
  mean_cos /= n;
  const double tz_per_px =
      sonar.range_resolution_m() / (mean_cos * 2 * sonar.max_elevation_rad());
  const auto verdict_at = [&](double tz) {
    return Analyze(sonar, Translation(0, 0, tz), options).motion.verdict;
  };
  EXPECT_EQ(verdict_at(1.001 * tz_per_px), MotionVerdict::kEffective);
  EXPECT_EQ(verdict_at(0.999 * tz_per_px), MotionVerdict::kWeak);
  EXPECT_EQ(verdict_at(0.1001 * tz_per_px), MotionVerdict::kWeak);
  EXPECT_EQ(verdict_at(0.0999 * tz_per_px), MotionVerdict::kDegenerate);
  // Thresholds are options.
  MotionObservabilityOptions strict = options;
  strict.effective_p10_from_px = 8.0;
  EXPECT_EQ(Analyze(sonar, Translation(0, 0, 0.08), strict).motion.verdict,
            MotionVerdict::kWeak);
}

TEST(MotionObservabilityTest, NonUniformBeamsUseTheLocalSpacing) {
  SonarGeometry geometry;
  geometry.num_beams = 5;
  geometry.beam_angles_deg = {-10.0, -4.0, 0.0, 2.0, 3.0};
  const SonarModel sonar(geometry);
  const Twist twist = RotationDeg(6, 0, 0);
  const double phi = DegToRad(2.0);
  const double cos2_phi = std::cos(phi) * std::cos(phi);
  // Between beams 0 and 1 the spacing is 6°, between 3 and 4 it is 1°.
  for (const auto& [theta_deg, spacing_deg] :
       std::vector<std::pair<double, double>>{{-7.0, 6.0}, {2.5, 1.0}}) {
    const double theta = DegToRad(theta_deg);
    EXPECT_NEAR(
        ElevationSensitivityPx(sonar, twist, 3.0, theta, phi).y(),
        -DegToRad(6.0) * std::cos(theta) / (cos2_phi * DegToRad(spacing_deg)),
        1e-9);
  }
}

TEST(MotionObservabilityTest, MapHoldsTheApertureDisplacementPerPixel) {
  SonarGeometry geometry;
  geometry.num_range_bins = 40;
  geometry.num_beams = 16;
  const SonarModel sonar(geometry);
  const Twist twist = RotationDeg(4, 3, 0);
  const Image map = ApertureDisplacementMap(sonar, twist, 10);
  ASSERT_EQ(map.rows(), 40);
  ASSERT_EQ(map.cols(), 16);
  for (int row : {0, 17, 39}) {
    for (int col : {0, 5, 15}) {
      const double expected =
          ApertureDisplacementPx(sonar, twist, sonar.RangeOfRow(double(row)),
                                 sonar.beam_azimuths_rad()[col], 10)
              .norm();
      EXPECT_NEAR(map(row, col), expected, 1e-5 * expected);
    }
  }
  // ω_y adds on one side of the boresight and subtracts on the other.
  EXPECT_GT(map(20, 15), map(20, 0));
}

TEST(MotionObservabilityTest, RejectsBadOptionsAndMotions) {
  const SonarModel sonar{SonarGeometry()};
  MotionObservability result;
  std::string error;
  const auto fails_naming = [&](const MotionObservabilityOptions& options,
                                const std::string& field) {
    EXPECT_FALSE(options.Check(&error));
    EXPECT_NE(error.find(field), std::string::npos) << error;
    EXPECT_FALSE(
        AnalyzeMotionObservability(sonar, Twist(), options, &result, &error));
  };
  MotionObservabilityOptions options;
  options.range_samples = 0;
  fails_naming(options, "range_samples");
  options = {};
  options.azimuth_samples = -2;
  fails_naming(options, "azimuth_samples");
  options = {};
  options.elevation_samples = 1;
  fails_naming(options, "elevation_samples");
  options = {};
  options.degenerate_p90_below_px = 0.0;
  fails_naming(options, "degenerate_p90_below_px");
  options = {};
  options.effective_p10_from_px = 0.05;
  fails_naming(options, "effective_p10_from_px");
  options = {};
  options.effective_p10_from_px = std::nan("");
  fails_naming(options, "effective_p10_from_px");

  Twist bad;
  bad.rotation_rad.y() = std::nan("");
  EXPECT_FALSE(AnalyzeMotionObservability(
      sonar, bad, MotionObservabilityOptions(), &result, &error));
  EXPECT_NE(error.find("non-finite"), std::string::npos);
}

TEST(MotionObservabilityTest, Names) {
  EXPECT_STREQ(ToString(MotionVerdict::kDegenerate), "degenerate");
  EXPECT_STREQ(ToString(MotionVerdict::kWeak), "weak");
  EXPECT_STREQ(ToString(MotionVerdict::kEffective), "effective");
  MotionVerdict verdict = MotionVerdict::kDegenerate;
  std::string error;
  EXPECT_TRUE(MotionVerdictFromString("weak", &verdict, &error)) << error;
  EXPECT_EQ(verdict, MotionVerdict::kWeak);
  EXPECT_FALSE(MotionVerdictFromString("unexplained", &verdict, &error));
  EXPECT_NE(error.find("'unexplained'"), std::string::npos) << error;
  EXPECT_STREQ(TwistComponentName(0), "tx");
  EXPECT_STREQ(TwistComponentName(5), "wz");
  EXPECT_STREQ(TwistComponentName(6), "none");
  const Twist only = TwistComponent(RotationDeg(1, 2, 3), 4);
  EXPECT_EQ(only.rotation_rad, Eigen::Vector3d(0, DegToRad(2), 0));
  EXPECT_EQ(only.translation_m, Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace fls3d
