// The point-cloud metrics against a dense ground-truth surface, computed by
// hand for a flat seabed: a sonar h = 1.026 m above it, pitched down by
// τ = 23.9°, range window [2, 3.536] m, so the grazing angle asin(h/r) runs
// from 30.86° at 2 m to 16.87° at 3.536 m (the ARIS mount of
// datasets/mount.h). In the beam-centre plane the seabed is the line
// x sin τ + z cos τ = h; a pixel at range r sees it at φ(r) = asin(h/r) - τ.
//
// An elevation error δ rotates the pixel's point by δ about the sonar, so
// its distance to the seabed line is D sin δ - h (1 - cos δ) ≈ D δ, with D =
// sqrt(r² - h²) the horizontal distance; symmetrically a seabed point at D
// is ≈ D δ from the rotated line of predicted points. With δ = 1 mrad a
// point is D millimetres off, so at τ = 3 mm:
//   precision = share of rows with D < 3 m, i.e. r < sqrt(9 + h²) =
//     3.17060 m: (3.17060 - 2) / 1.536 = 0.762106;
//   recall = share of the seabed (uniform in D over [D(2), D(3.536)] =
//     [1.716777, 3.383876] m) with D < 3 m: 0.769734;
//   f-score = 2 P R / (P + R) = 0.765901; at 1 mm nothing is that close.
// Mean squared distances: accuracy = δ² (mean r² over the window - h²) =
// 6.805756e-6 m², completeness = δ² (D_max³ - D_min³) / (3 (D_max - D_min))
// = 6.735769e-6 m², CD = 500 (sum) = 6.770762e-3.
#include <gtest/gtest.h>

#include <cmath>

#include "eval/frame_metrics.h"
#include "eval/surface_polylines.h"

namespace fls3d {
namespace {

constexpr double kHeight = 1.026;
constexpr double kTilt = 23.9 * M_PI / 180.0;

SonarGeometry FineRangeSonar() {
  SonarGeometry g;
  g.range_min_m = 2.0;
  g.range_max_m = 3.536;
  g.num_range_bins = 6144;  // 0.25 mm: the grid's own gaps are negligible
  g.num_beams = 3;          // the middle one at azimuth 0 is the one used
  g.azimuth_fov_deg = 3.0;
  g.elevation_aperture_deg = 14.5;
  return g;
}

// The seabed line between the window's ends, in the plane y = 0.
SurfacePolylines SeabedSection() {
  SurfacePolylines surface;
  for (double r : {2.0, 3.536}) {
    const double phi = std::asin(kHeight / r) - kTilt;
    surface.vertices.push_back(PointFromPolar(r, 0.0, phi).cast<float>());
  }
  surface.edges.push_back({0, 1});
  return surface;
}

// The true elevation plus offset_rad in the middle beam, NaN elsewhere.
Image OffsetMap(const SonarModel& sonar, double offset_rad) {
  Image map(sonar.rows(), sonar.cols(), std::nanf(""));
  for (int i = 0; i < sonar.rows(); ++i) {
    map(i, 1) = static_cast<float>(
        std::asin(kHeight / sonar.RangeOfRow(double(i))) - kTilt + offset_rad);
  }
  return map;
}

TEST(SurfaceMetricsTest, SeabedAtKnownGrazingAnglesWithAOneMilliradianError) {
  const SonarModel sonar(FineRangeSonar());
  ASSERT_NEAR(sonar.AzimuthOfCol(1.0), 0.0, 1e-15);
  const SurfacePolylines seabed = SeabedSection();
  FrameMetrics m;
  std::string error;
  ASSERT_TRUE(EvaluateFrame(sonar, "plane", OffsetMap(sonar, 1e-3),
                            OffsetMap(sonar, 0.0), &seabed, EvalOptions(), &m,
                            &error))
      << error;
  EXPECT_EQ(m.cloud_truth, CloudTruth::kSurface);
  EXPECT_NEAR(m.elevation.mae_rad, 1e-3, 1e-6);
  // The seabed section is D_max - D_min = 1.667099 m long, sampled every
  // 0.2 mm, its two vertices included.
  EXPECT_NEAR(m.cloud.num_truth_points, 1.667099 / 0.0002 + 1, 2);
  ASSERT_EQ(m.cloud.fscores.size(), 2u);
  const FScore& f1 = m.cloud.fscores[0];
  const FScore& f3 = m.cloud.fscores[1];
  EXPECT_EQ(f1.precision, 0.0);  // every point is >= 1.7 mm off
  EXPECT_EQ(f1.recall, 0.0);
  EXPECT_EQ(f1.fscore, 0.0);
  // Shares of a 6144-row grid and of 0.2 mm samples: within 1e-3 of the
  // continuous values above.
  EXPECT_NEAR(f3.precision, 0.762106, 1e-3);
  EXPECT_NEAR(f3.recall, 0.769734, 1e-3);
  EXPECT_NEAR(f3.fscore, 0.765901, 1e-3);
  EXPECT_NEAR(m.cloud.accuracy_m2, 6.805756e-6, 0.005 * 6.8e-6);
  EXPECT_NEAR(m.cloud.completeness_m2, 6.735769e-6, 0.005 * 6.7e-6);
  EXPECT_NEAR(m.cloud.chamfer, 6.770762e-3, 0.005 * 6.77e-3);
}

TEST(SurfaceMetricsTest, ThePerfectMapLiesOnTheSurface) {
  const SonarModel sonar(FineRangeSonar());
  const SurfacePolylines seabed = SeabedSection();
  FrameMetrics m;
  std::string error;
  ASSERT_TRUE(EvaluateFrame(sonar, "plane", OffsetMap(sonar, 0.0),
                            OffsetMap(sonar, 0.0), &seabed, EvalOptions(), &m,
                            &error))
      << error;
  // Points 0.25 mm / cos(graze) <= 0.292 mm apart along the line: every
  // seabed sample is within 0.146 mm of one, and each point within 0.1 mm
  // (half the sample spacing) of a sample.
  EXPECT_LT(m.cloud.accuracy_m2, 0.1e-3 * 0.1e-3);
  EXPECT_LT(m.cloud.completeness_m2, 0.15e-3 * 0.15e-3);
  for (const FScore& f : m.cloud.fscores) {
    EXPECT_EQ(f.precision, 1.0);
    EXPECT_EQ(f.recall, 1.0);
  }
}

// The grid ground truth of the same perfect map at the sonar's usual 3 mm
// bins: identical clouds, so CD = 0 and F = 1; EvaluateFrame without a
// surface says it used the grid.
TEST(SurfaceMetricsTest, WithoutASurfaceTheGridIsTheTruth) {
  SonarGeometry g = FineRangeSonar();
  g.num_range_bins = 512;
  const SonarModel sonar(g);
  FrameMetrics m;
  std::string error;
  ASSERT_TRUE(EvaluateFrame(sonar, "plane", OffsetMap(sonar, 0.0),
                            OffsetMap(sonar, 0.0), EvalOptions(), &m, &error))
      << error;
  EXPECT_EQ(m.cloud_truth, CloudTruth::kGrid);
  EXPECT_STREQ(CloudTruthName(m.cloud_truth), "grid");
  EXPECT_EQ(m.cloud.num_truth_points, 512);
  EXPECT_NEAR(m.cloud.chamfer, 0.0, 1e-12);
}

TEST(SurfaceMetricsTest, SamplingPutsPointsAtMostTheSpacingApart) {
  SurfacePolylines s;
  s.vertices = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.001f, 0, 0),
                Eigen::Vector3f(0, 1, 0)};
  s.edges = {{0, 1}};  // vertex 2 is isolated: kept, no edge
  EXPECT_EQ(SurfaceSampleCount(s, 0.0003), 3 + 3);  // ceil(1/0.3) - 1
  const PointCloud cloud = SampleSurfacePolylines(s, 0.0003);
  ASSERT_EQ(cloud.size(), 6u);
  EXPECT_NEAR(cloud[3].x(), 0.00025, 1e-9);
  EXPECT_NEAR(cloud[5].x(), 0.00075, 1e-9);
}

TEST(SurfaceMetricsTest, TooManySamplesIsAnErrorNamingTheFrame) {
  const SonarModel sonar(FineRangeSonar());
  const SurfacePolylines seabed = SeabedSection();
  EvalOptions options;
  options.max_surface_samples = 1000;
  FrameMetrics m;
  std::string error;
  EXPECT_FALSE(EvaluateFrame(sonar, "plane", OffsetMap(sonar, 0.0),
                             OffsetMap(sonar, 0.0), &seabed, options, &m,
                             &error));
  EXPECT_NE(error.find("frame plane"), std::string::npos) << error;
  options.surface_spacing_m = 0.002;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("surface_spacing_m"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
