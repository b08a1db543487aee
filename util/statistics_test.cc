#include "util/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace fls3d {
namespace {

// Moved from eval/elevation_error_test.cc with Median itself.
TEST(StatisticsTest, MedianOfOddEvenAndEmptySets) {
  std::vector<double> odd = {5.0, 1.0, 3.0};
  EXPECT_EQ(Median(&odd), 3.0);
  std::vector<double> even = {4.0, 1.0, 3.0, 10.0};
  EXPECT_EQ(Median(&even), 3.5);
  std::vector<double> empty;
  EXPECT_TRUE(std::isnan(Median(&empty)));
}

TEST(StatisticsTest, MedianWithoutNaNSkipsNaNAndCountsInfinity) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(MedianWithoutNaN({nan, 2.0, nan, 4.0, 9.0}), 4.0);
  EXPECT_EQ(MedianWithoutNaN({1.0, inf, inf}), inf);
  EXPECT_EQ(MedianWithoutNaN({1.0, 3.0, nan}), 2.0);
  EXPECT_TRUE(std::isnan(MedianWithoutNaN({nan, nan})));
  EXPECT_TRUE(std::isnan(MedianWithoutNaN({})));
}

}  // namespace
}  // namespace fls3d
