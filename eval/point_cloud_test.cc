#include "eval/point_cloud.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fls3d {
namespace {

TEST(PointCloudTest, OnePointPerFinitePixelAtItsRangeAzimuthAndElevation) {
  SonarGeometry geometry;
  geometry.num_range_bins = 6;
  geometry.num_beams = 4;
  const SonarModel sonar(geometry);
  Image elevation(6, 4);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 4; ++j) elevation(i, j) = 0.02f * (i - j);
  }
  elevation(2, 1) = std::nanf("");
  elevation(5, 3) = std::nanf("");
  const PointCloud cloud = PointCloudFromElevation(sonar, elevation);
  ASSERT_EQ(cloud.size(), 22u);
  size_t k = 0;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (!std::isfinite(elevation(i, j))) continue;
      double r, theta, phi;
      PolarFromPoint(cloud[k++], &r, &theta, &phi);
      EXPECT_NEAR(r, 2.0 + (i + 0.5) * (3.536 - 2.0) / 6, 1e-12);
      EXPECT_NEAR(theta, DegToRad(-15.0 + (j + 0.5) * 7.5), 1e-12);
      EXPECT_NEAR(phi, elevation(i, j), 1e-12);
    }
  }
}

}  // namespace
}  // namespace fls3d
