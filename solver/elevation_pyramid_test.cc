#include "solver/elevation_pyramid.h"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support/test_scene.h"

namespace fls3d {
namespace {

TEST(ElevationPyramidTest, CoarseCentresAreTheMidpointsOfFinePairs) {
  SonarGeometry g;
  g.num_range_bins = 64;
  g.num_beams = 32;
  const SonarModel fine(g);
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(fine, Twist(), &data, &truth);
  CoarseProblem coarse;
  ASSERT_TRUE(HalveProblem(data, &coarse));
  const SonarModel& c = *coarse.sonar;
  ASSERT_EQ(c.rows(), 32);
  ASSERT_EQ(c.cols(), 16);
  for (int i = 0; i < 32; ++i) {
    EXPECT_NEAR(c.RangeOfRow(double(i)),
                0.5 * (fine.RangeOfRow(2.0 * i) + fine.RangeOfRow(2.0 * i + 1)),
                1e-12);
  }
  for (int j = 0; j < 16; ++j) {
    EXPECT_NEAR(
        c.AzimuthOfCol(double(j)),
        0.5 * (fine.AzimuthOfCol(2.0 * j) + fine.AzimuthOfCol(2.0 * j + 1)),
        1e-12);
  }
  EXPECT_FLOAT_EQ(coarse.data.target(3, 4),
                  0.25f * (data.target(6, 8) + data.target(6, 9) +
                           data.target(7, 8) + data.target(7, 9)));
  EXPECT_EQ(coarse.data.sources.size(), 2u);
  std::string error;
  EXPECT_TRUE(coarse.data.Check(&error)) << error;
}

TEST(ElevationPyramidTest, UpsamplingAPlaneIsExactInsideAndSkipsNaN) {
  Image coarse(8, 6);
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 6; ++j) coarse(i, j) = 0.01f * i - 0.02f * j;
  }
  const Image fine = UpsampleElevation(coarse, 16, 12);
  // Fine pixel (i, j) sits at coarse coordinate ((i - 0.5) / 2, (j - 0.5) / 2).
  for (int i = 1; i < 15; ++i) {
    for (int j = 1; j < 11; ++j) {
      EXPECT_NEAR(fine(i, j), 0.01 * (i - 0.5) / 2 - 0.02 * (j - 0.5) / 2,
                  1e-6);
    }
  }
  coarse(2, 2) = std::nanf("");
  const Image holes = UpsampleElevation(coarse, 16, 12);
  EXPECT_TRUE(std::isfinite(holes(4, 4)));  // neighbours stand in
  EXPECT_NEAR(holes(5, 5), fine(5, 5), 0.02);
}

TEST(ElevationPyramidTest, TooSmallProblemsAreNotHalved) {
  SonarGeometry g;
  g.num_range_bins = 6;
  g.num_beams = 32;
  const SonarModel sonar(g);
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Twist(), &data, &truth);
  CoarseProblem coarse;
  EXPECT_FALSE(HalveProblem(data, &coarse));
}

}  // namespace
}  // namespace fls3d
