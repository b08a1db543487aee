#include "util/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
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

TEST(StatisticsTest, RobustScalesTakeTheUpperMiddle) {
  std::vector<double> even = {4.0, 1.0, 3.0, 10.0};
  EXPECT_EQ(UpperMedian(&even), 4.0);  // not averaged with 3
  std::vector<double> empty;
  EXPECT_EQ(UpperMedian(&empty), 0.0);
  // |e| = 1, 2, 3, 5: the upper middle 3.
  EXPECT_DOUBLE_EQ(ZeroCentredScale({-2.0, 1.0, 5.0, -3.0}), 1.4826 * 3.0);
  // Centre 7 (upper middle of 1, 6, 7, 9); |e − 7| = 6, 1, 0, 2: 2.
  EXPECT_DOUBLE_EQ(MadScale({9.0, 1.0, 7.0, 6.0}), 1.4826 * 2.0);
  // MadScale does not depend on where the values are centred.
  EXPECT_DOUBLE_EQ(MadScale({109.0, 101.0, 107.0, 106.0}), 1.4826 * 2.0);
  EXPECT_EQ(ZeroCentredScale({}), 0.0);
  EXPECT_EQ(MadScale({}), 0.0);
}

// On a large Gaussian sample both recover σ (the 1.4826 factor).
TEST(StatisticsTest, RobustScalesRecoverAGaussiansSigma) {
  std::mt19937 random(7);
  std::normal_distribution<double> gaussian(0.0, 2.0);
  std::vector<double> sample(20000);
  for (double& v : sample) v = gaussian(random);
  EXPECT_NEAR(ZeroCentredScale(sample), 2.0, 0.05);
  for (double& v : sample) v += 5.0;
  EXPECT_NEAR(MadScale(sample), 2.0, 0.05);
}

}  // namespace
}  // namespace fls3d
