#include "eval/elevation_error.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fls3d {
namespace {

TEST(ElevationErrorTest, CountsOnlyPixelsWithBoth) {
  Image estimate(2, 2, 0.1f), truth(2, 2, 0.0f);
  estimate(0, 0) = std::nanf("");
  truth(1, 1) = std::nanf("");
  estimate(0, 1) = 0.3f;
  const ElevationErrorStats stats = CompareElevation(estimate, truth);
  EXPECT_EQ(stats.num_pixels, 2);        // (0,1) and (1,0)
  EXPECT_EQ(stats.num_truth_pixels, 3);  // all but (1,1)
  EXPECT_NEAR(stats.coverage(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(stats.mae_rad, 0.2, 1e-6);               // (0.3 + 0.1) / 2
  EXPECT_NEAR(stats.median_abs_error_rad, 0.2, 1e-6);  // mean of the two
}

TEST(ElevationErrorTest, AConstantOffsetIsTheMae) {
  Image truth(4, 3), estimate(4, 3);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      truth(i, j) = 0.01f * (i - j);
      estimate(i, j) = truth(i, j) + ((i + j) % 2 == 0 ? 0.02f : -0.02f);
    }
  }
  const ElevationErrorStats stats = CompareElevation(estimate, truth);
  EXPECT_EQ(stats.num_pixels, 12);
  EXPECT_NEAR(stats.mae_rad, 0.02, 1e-6);
  EXPECT_NEAR(stats.median_abs_error_rad, 0.02, 1e-6);
  EXPECT_DOUBLE_EQ(stats.coverage(), 1.0);
}

TEST(ElevationErrorTest, NoComparablePixelsGivesZeroCounts) {
  const Image nan_map(2, 2, std::nanf(""));
  const ElevationErrorStats none = CompareElevation(Image(2, 2), nan_map);
  EXPECT_EQ(none.num_pixels, 0);
  EXPECT_EQ(none.num_truth_pixels, 0);
  EXPECT_EQ(none.coverage(), 0.0);
  const ElevationErrorStats unsolved = CompareElevation(nan_map, Image(2, 2));
  EXPECT_EQ(unsolved.num_pixels, 0);
  EXPECT_EQ(unsolved.num_truth_pixels, 4);
  EXPECT_EQ(unsolved.coverage(), 0.0);
  // Issue 21, case 10: no pixel compared is an undefined error, not zero.
  for (const ElevationErrorStats& s : {none, unsolved}) {
    EXPECT_TRUE(std::isnan(s.mae_rad));
    EXPECT_TRUE(std::isnan(s.median_abs_error_rad));
  }
  EXPECT_EQ(CompareElevation(Image(2, 3), Image(3, 2)).num_truth_pixels, 0);
}

}  // namespace
}  // namespace fls3d
