#include "solver/inverse_warp.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "solver/motion_field.h"

namespace fls3d {
namespace {

SonarGeometry SmallSonar() {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  return g;
}

// A smooth image with texture in both directions, so that derivatives are
// informative everywhere.
Image SmoothTexture(const SonarModel& sonar) {
  Image image(sonar.rows(), sonar.cols());
  for (int i = 0; i < sonar.rows(); ++i) {
    for (int j = 0; j < sonar.cols(); ++j) {
      image(i, j) = 0.5f + 0.3f * std::sin(0.21 * i) * std::cos(0.37 * j) +
                    0.1f * std::sin(0.05 * i * j);
    }
  }
  return image;
}

TEST(InverseWarpTest, IdentityMotionWarpsAnImageOntoItself) {
  const SonarModel sonar(SmallSonar());
  const Image source = SmoothTexture(sonar);
  Image elevation(sonar.rows(), sonar.cols());
  for (int i = 0; i < sonar.rows(); ++i) {
    for (int j = 0; j < sonar.cols(); ++j) {
      elevation(i, j) = sonar.max_elevation_rad() * std::sin(0.3 * i + j);
    }
  }
  Image synthetic;
  Mask valid;
  WarpImage(InverseWarp(sonar, Rigid3d()), source, elevation, &synthetic,
            &valid);
  for (int i = 0; i < sonar.rows(); ++i) {
    for (int j = 0; j < sonar.cols(); ++j) {
      ASSERT_EQ(valid[i * sonar.cols() + j], 1) << i << "," << j;
      ASSERT_NEAR(synthetic(i, j), source(i, j), 1e-5) << i << "," << j;
    }
  }
}

// Independent forward projection: the world point of the target pixel, seen
// from the source pose, projected with the uniform-beam closed form.
void BruteForceProject(const SonarGeometry& g, const Rigid3d& world_from_target,
                       const Rigid3d& world_from_source, double row_t,
                       double col_t, double phi, double* row_s, double* col_s) {
  const double dr = (g.range_max_m - g.range_min_m) / g.num_range_bins;
  const double fov = DegToRad(g.azimuth_fov_deg);
  const double dtheta = fov / g.num_beams;
  const double r = g.range_min_m + (row_t + 0.5) * dr;
  const double theta = -fov / 2 + (col_t + 0.5) * dtheta;
  const Eigen::Vector3d p(r * std::cos(phi) * std::cos(theta),
                          r * std::cos(phi) * std::sin(theta),
                          r * std::sin(phi));
  const Eigen::Vector3d world =
      world_from_target.rotation * p + world_from_target.translation;
  const Eigen::Vector3d q = world_from_source.rotation.conjugate() *
                            (world - world_from_source.translation);
  *row_s = (q.norm() - g.range_min_m) / dr - 0.5;
  *col_s = (std::atan2(q.y(), q.x()) + fov / 2) / dtheta - 0.5;
}

TEST(InverseWarpTest, AgreesWithBruteForceForwardProjection) {
  const SonarGeometry g = SmallSonar();
  const SonarModel sonar(g);
  const Rigid3d world_from_target = RigidFromRotationVector(
      Eigen::Vector3d(0.1, 0.4, -0.2), Eigen::Vector3d(2.0, -1.0, 0.5));
  const Rigid3d world_from_source =
      world_from_target *
      RigidFromRotationVector(Eigen::Vector3d(DegToRad(6.0), 0.01, -0.02),
                              Eigen::Vector3d(0.03, -0.02, 0.05));
  const InverseWarp warp(
      sonar, SourceFromTarget(world_from_source, world_from_target));
  for (double row = 0; row < sonar.rows(); row += 5.5) {
    for (double col = 0; col < sonar.cols(); col += 3.25) {
      for (double phi : {-0.1, -0.02, 0.0, 0.05, 0.12}) {
        const WarpedPixel<double> w = warp.Warp(row, col, phi);
        double row_s, col_s;
        BruteForceProject(g, world_from_target, world_from_source, row, col,
                          phi, &row_s, &col_s);
        ASSERT_NEAR(w.row, row_s, 1e-9);
        ASSERT_NEAR(w.col, col_s, 1e-9);
      }
    }
  }
}

TEST(InverseWarpTest, JetDerivativeMatchesCentralDifferences) {
  const SonarModel sonar(SmallSonar());
  const Image source = SmoothTexture(sonar);
  const Twist twist{Eigen::Vector3d(0.02, 0.01, 0.08),
                    Eigen::Vector3d(DegToRad(8.0), DegToRad(1.0), 0.02)};
  const InverseWarp warp(sonar, SourceFromTargetOfTwist(twist));
  using Jet = ceres::Jet<double, 1>;
  const double h = 1e-7;
  int checked = 0;
  for (double row = 3; row < sonar.rows() - 3; row += 7) {
    for (double col = 3; col < sonar.cols() - 3; col += 5) {
      for (double phi : {-0.08, 0.0, 0.07}) {
        Jet intensity;
        WarpedPixel<Jet> w;
        if (!warp.WarpAndSample(source, row, col, Jet(phi, 0), &intensity,
                                &w)) {
          continue;
        }
        const WarpedPixel<double> plus = warp.Warp(row, col, phi + h);
        const WarpedPixel<double> minus = warp.Warp(row, col, phi - h);
        EXPECT_NEAR(w.row.v[0], (plus.row - minus.row) / (2 * h), 1e-5);
        EXPECT_NEAR(w.col.v[0], (plus.col - minus.col) / (2 * h), 1e-5);
        EXPECT_NEAR(w.elevation_rad.v[0],
                    (plus.elevation_rad - minus.elevation_rad) / (2 * h), 1e-6);
        // The bilinear patch is smooth away from pixel boundaries; skip
        // points whose ±h samples straddle one.
        if (std::floor(plus.row) != std::floor(minus.row) ||
            std::floor(plus.col) != std::floor(minus.col)) {
          continue;
        }
        const double fd = (SampleBilinear(source, plus.row, plus.col) -
                           SampleBilinear(source, minus.row, minus.col)) /
                          (2 * h);
        EXPECT_NEAR(intensity.v[0], fd, 1e-4 * (1.0 + std::abs(fd)));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50);
}

// The fast paths (beam tables at integer columns, no source elevation when
// only the sample is wanted, the aperture test without atan2) agree with the
// full warp, at beam centres and between them, including fan and aperture
// edges.
TEST(InverseWarpTest, FastPathsAgreeWithTheFullWarp) {
  const SonarModel sonar(SmallSonar());
  const Image source = SmoothTexture(sonar);
  const Twist twist{Eigen::Vector3d(0.05, 0.03, 0.06),
                    Eigen::Vector3d(DegToRad(9.0), DegToRad(4.0), 0.1)};
  const InverseWarp warp(sonar, SourceFromTargetOfTwist(twist));
  using Jet = ceres::Jet<double, 1>;
  const double bound = sonar.max_elevation_rad();
  int inside = 0, outside = 0;
  for (double row = 0; row < sonar.rows(); row += 3) {
    for (double col = -0.5; col <= sonar.cols() - 0.5; col += 0.75) {
      for (double phi = -bound; phi <= bound; phi += bound / 4) {
        const WarpedPixel<double> full = warp.Warp(row, col, phi);
        EXPECT_EQ(warp.Sees(row, col, phi), full.inside)
            << row << "," << col << "," << phi;
        EXPECT_EQ(full.inside, sonar.InImage(full.row, full.col) &&
                                   sonar.InAperture(full.elevation_rad));
        double fast;
        EXPECT_EQ(warp.WarpAndSample(source, row, col, phi, &fast),
                  full.inside);
        EXPECT_NEAR(fast, SampleBilinear(source, full.row, full.col), 1e-12);
        double tabulated;
        EXPECT_EQ(warp.WarpAndSample(source, row, col, ElevationCosSin(phi),
                                     &tabulated),
                  full.inside);
        EXPECT_DOUBLE_EQ(tabulated, fast);
        Jet fast_jet, full_jet;
        WarpedPixel<Jet> full_warped;
        warp.WarpAndSample(source, row, col, Jet(phi, 0), &fast_jet);
        warp.WarpAndSample(source, row, col, Jet(phi, 0), &full_jet,
                           &full_warped);
        EXPECT_NEAR(fast_jet.a, full_jet.a, 1e-12);
        EXPECT_NEAR(fast_jet.v[0], full_jet.v[0],
                    1e-9 * (1.0 + std::abs(full_jet.v[0])));
        (full.inside ? inside : outside)++;
      }
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

TEST(InverseWarpTest, ReportsPointsOutsideTheSourceFan) {
  const SonarModel sonar(SmallSonar());
  // A pure z rotation of 40° turns every beam out of the 30° fan.
  const InverseWarp turned(
      sonar, RigidFromRotationVector(Eigen::Vector3d(0, 0, DegToRad(40.0)),
                                     Eigen::Vector3d::Zero()));
  EXPECT_FALSE(turned.Warp(10.0, 16.0, 0.0).inside);
  // A translation of 1 m backwards pushes near rows beyond range_max? No:
  // forward by 1 m brings far points nearer than range_min.
  const InverseWarp forward(sonar, Rigid3d(Eigen::Quaterniond::Identity(),
                                           Eigen::Vector3d(-1.0, 0, 0)));
  EXPECT_FALSE(forward.Warp(10.0, 16.0, 0.0).inside);
  // A 10° roll about y moves elevations near the edge out of the aperture.
  const InverseWarp pitched(
      sonar, RigidFromRotationVector(Eigen::Vector3d(0, DegToRad(10.0), 0),
                                     Eigen::Vector3d::Zero()));
  EXPECT_FALSE(pitched.Warp(10.0, 16.0, -sonar.max_elevation_rad()).inside);
  // A small motion keeps central pixels inside.
  const InverseWarp small(
      sonar, RigidFromRotationVector(Eigen::Vector3d(DegToRad(2.0), 0, 0),
                                     Eigen::Vector3d(0.01, 0, 0)));
  EXPECT_TRUE(small.Warp(30.0, 16.0, 0.02).inside);
}

}  // namespace
}  // namespace fls3d
