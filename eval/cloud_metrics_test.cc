#include "eval/cloud_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace fls3d {
namespace {

using Eigen::Vector3d;

TEST(CloudMetricsTest, NearestSquaredDistancesOfKnownPoints) {
  const PointCloud reference = {Vector3d(0, 0, 0), Vector3d(1, 0, 0),
                                Vector3d(0, 2, 0)};
  const std::vector<double> d2 = NearestSquaredDistances(
      reference, {Vector3d(0.1, 0, 0), Vector3d(1, 0.5, 0), Vector3d(0, 2, 3)});
  ASSERT_EQ(d2.size(), 3u);
  EXPECT_NEAR(d2[0], 0.01, 1e-15);
  EXPECT_NEAR(d2[1], 0.25, 1e-15);
  EXPECT_NEAR(d2[2], 9.0, 1e-15);
  const std::vector<double> none = NearestSquaredDistances({}, reference);
  ASSERT_EQ(none.size(), 3u);
  EXPECT_TRUE(std::isinf(none[0]));
}

TEST(CloudMetricsTest, KdTreeEqualsBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PointCloud a(400), b(300);
  for (Vector3d& p : a) p = Vector3d(u(rng), u(rng), u(rng));
  for (Vector3d& p : b) p = Vector3d(u(rng), u(rng), 0.1 * u(rng));
  const std::vector<double> d2 = NearestSquaredDistances(a, b);
  for (size_t q = 0; q < b.size(); ++q) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vector3d& p : a) best = std::min(best, (p - b[q]).squaredNorm());
    ASSERT_NEAR(d2[q], best, 1e-15) << q;
  }
}

// S1 = predicted, S2 = truth, metres. Nearest neighbours:
//   S1 (0,0,0) -> (0,0,0.5mm): 0.5 mm;  S1 (2mm,0,0) -> (0,0,0.5mm): 2.06 mm
//   S2 (0,0,0.5mm) -> (0,0,0): 0.5 mm;  S2 (10mm,0,0) -> (2mm,0,0): 8 mm
TEST(CloudMetricsTest, TwoKnownPointSets) {
  const PointCloud predicted = {Vector3d(0, 0, 0), Vector3d(0.002, 0, 0)};
  const PointCloud truth = {Vector3d(0, 0, 0.0005), Vector3d(0.01, 0, 0)};
  CloudMetricsOptions options;
  options.fscore_thresholds_m = {0.0001, 0.001, 0.003, 0.01};
  const CloudComparison c = CompareClouds(predicted, truth, options);
  EXPECT_EQ(c.num_predicted_points, 2);
  EXPECT_EQ(c.num_truth_points, 2);
  EXPECT_NEAR(c.accuracy_m2, (0.25e-6 + 4.25e-6) / 2, 1e-18);
  EXPECT_NEAR(c.completeness_m2, (0.25e-6 + 64e-6) / 2, 1e-18);
  // Eq. 19 with ν = 500.
  EXPECT_NEAR(c.chamfer, 500 * (2.25e-6 + 32.125e-6), 1e-12);
  ASSERT_EQ(c.fscores.size(), 4u);
  // 0.1 mm: no point is that close.
  EXPECT_EQ(c.fscores[0].precision, 0.0);
  EXPECT_EQ(c.fscores[0].recall, 0.0);
  EXPECT_EQ(c.fscores[0].fscore, 0.0);
  // 1 mm: the 0.5 mm pair on each side, not 2.06 mm or 8 mm.
  EXPECT_DOUBLE_EQ(c.fscores[1].threshold_m, 0.001);
  EXPECT_DOUBLE_EQ(c.fscores[1].precision, 0.5);
  EXPECT_DOUBLE_EQ(c.fscores[1].recall, 0.5);
  EXPECT_DOUBLE_EQ(c.fscores[1].fscore, 0.5);
  // 3 mm: both predicted points, one truth point (8 mm stays out).
  EXPECT_DOUBLE_EQ(c.fscores[2].precision, 1.0);
  EXPECT_DOUBLE_EQ(c.fscores[2].recall, 0.5);
  EXPECT_DOUBLE_EQ(c.fscores[2].fscore, 2.0 / 3.0);
  // 10 mm: everything.
  EXPECT_DOUBLE_EQ(c.fscores[3].fscore, 1.0);
}

TEST(CloudMetricsTest, AThresholdIsStrict) {
  const PointCloud predicted = {Vector3d(0, 0, 0)};
  const PointCloud truth = {Vector3d(0.5, 0, 0)};
  CloudMetricsOptions options;
  options.fscore_thresholds_m = {0.5, 0.5000001};
  const CloudComparison c = CompareClouds(predicted, truth, options);
  EXPECT_EQ(c.fscores[0].fscore, 0.0);  // "< τ", as Table II's "< 1 mm"
  EXPECT_EQ(c.fscores[1].fscore, 1.0);
}

TEST(CloudMetricsTest, IdenticalCloudsAreAPerfectScore) {
  const PointCloud cloud = {Vector3d(1, 0, 0), Vector3d(2, 1, 0),
                            Vector3d(3, 0, 1)};
  const CloudComparison c = CompareClouds(cloud, cloud, CloudMetricsOptions());
  EXPECT_EQ(c.chamfer, 0.0);
  for (const FScore& f : c.fscores) EXPECT_EQ(f.fscore, 1.0);
}

TEST(CloudMetricsTest, EmptyClouds) {
  const PointCloud some = {Vector3d(1, 0, 0), Vector3d(2, 0, 0)};
  const CloudMetricsOptions options;
  // Nothing predicted: recall 0, precision undefined, F 0, no chamfer.
  const CloudComparison none = CompareClouds({}, some, options);
  EXPECT_EQ(none.num_predicted_points, 0);
  EXPECT_TRUE(std::isnan(none.chamfer));
  EXPECT_TRUE(std::isnan(none.accuracy_m2));
  EXPECT_TRUE(std::isnan(none.completeness_m2));
  EXPECT_TRUE(std::isnan(none.fscores[0].precision));
  EXPECT_EQ(none.fscores[0].recall, 0.0);
  EXPECT_EQ(none.fscores[0].fscore, 0.0);
  // No truth: precision 0, recall undefined.
  const CloudComparison no_truth = CompareClouds(some, {}, options);
  EXPECT_EQ(no_truth.fscores[1].precision, 0.0);
  EXPECT_TRUE(std::isnan(no_truth.fscores[1].recall));
  EXPECT_EQ(no_truth.fscores[1].fscore, 0.0);
  EXPECT_TRUE(std::isnan(no_truth.chamfer));
  // Neither: nothing is defined.
  const CloudComparison neither = CompareClouds({}, {}, options);
  EXPECT_TRUE(std::isnan(neither.fscores[0].fscore));
  EXPECT_TRUE(std::isnan(neither.chamfer));
}

TEST(CloudMetricsTest, HarmonicFScore) {
  EXPECT_DOUBLE_EQ(HarmonicFScore(0.5, 1.0), 2.0 / 3.0);
  EXPECT_EQ(HarmonicFScore(0.0, 0.0), 0.0);
  EXPECT_EQ(HarmonicFScore(std::nan(""), 0.0), 0.0);
  EXPECT_TRUE(std::isnan(HarmonicFScore(std::nan(""), 0.5)));
}

TEST(CloudMetricsTest, CheckNamesTheBadField) {
  CloudMetricsOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error)) << error;
  options.chamfer_scale = 0.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("chamfer_scale = 0"), std::string::npos) << error;
  options = CloudMetricsOptions();
  options.fscore_thresholds_m = {0.001, -1.0};
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("fscore_thresholds_m[1] = -1"), std::string::npos)
      << error;
  options.fscore_thresholds_m = {std::nan("")};
  EXPECT_FALSE(options.Check(&error));
}

}  // namespace
}  // namespace fls3d
