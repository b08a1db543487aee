#include "solver/elevation_sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "test_support/test_scene.h"

namespace fls3d {
namespace {

using test_util::Mae;
using test_util::Roll;
using test_util::SmallSonar;

ElevationSweepOptions ZnccSweep() {
  ElevationSweepOptions options;
  options.cost = SweepCost::kZncc;
  return options;
}

// The L1 sweep (the default until 2026-12-24).
ElevationSweepOptions L1Sweep() {
  ElevationSweepOptions options;
  options.cost = SweepCost::kL1;
  return options;
}

// Every source image mapped through I' = gain(i) I + offset, with gain a
// function of the source's range row.
template <typename Gain>
void ChangeBrightness(Gain gain, double offset, ElevationProblemData* data) {
  for (ElevationSource& source : data->sources) {
    for (int i = 0; i < source.image.rows(); ++i) {
      for (int j = 0; j < source.image.cols(); ++j) {
        source.image(i, j) =
            static_cast<float>(gain(i) * source.image(i, j) + offset);
      }
    }
  }
}

TEST(ElevationSweepTest, ZnccIsInvariantToAnAffineBrightnessChange) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  ElevationSweepResult plain, changed;
  SweepElevation(ZnccSweep(), data, &plain);
  ChangeBrightness([](int) { return 0.55; }, 0.1, &data);
  SweepElevation(ZnccSweep(), data, &changed);
  int differ = 0, count = 0;
  for (size_t p = 0; p < truth.size(); ++p) {
    ASSERT_EQ(plain.seen[p], changed.seen[p]);
    if (!plain.seen[p]) continue;
    ++count;
    // Bilinear sampling is linear, so only rounding differs.
    if (std::abs(plain.elevation_rad.data()[p] -
                 changed.elevation_rad.data()[p]) > 1e-4) {
      ++differ;
    }
  }
  EXPECT_GT(count, 0);
  EXPECT_LE(differ, count / 200) << differ << " of " << count;
}

TEST(ElevationSweepTest, ZnccRecoversThePlaneUnderAGainChangeWhereL1Fails) {
  const SonarModel sonar(SmallSonar());
  ElevationProblemData data;
  Image truth;
  test_util::MakePlaneTriplet(sonar, Roll(8.0), &data, &truth);
  ElevationSweepResult l1_constant, zncc_constant;
  SweepElevation(L1Sweep(), data, &l1_constant);
  SweepElevation(ZnccSweep(), data, &zncc_constant);
  // A receiver gain falling from 1.3 to 0.7 over the range rows (a time-
  // varied gain curve that the target does not share).
  const int rows = sonar.rows();
  ChangeBrightness([rows](int i) { return 1.3 - 0.6 * i / (rows - 1.0); }, 0.0,
                   &data);
  ElevationSweepResult l1, zncc;
  SweepElevation(L1Sweep(), data, &l1);
  SweepElevation(ZnccSweep(), data, &zncc);
  int count = 0;
  const double l1_mae_constant = Mae(l1_constant.elevation_rad, truth, &count);
  const double zncc_mae_constant =
      Mae(zncc_constant.elevation_rad, truth, &count);
  const double l1_mae = Mae(l1.elevation_rad, truth, &count);
  const double zncc_mae = Mae(zncc.elevation_rad, truth, &count);
  RecordProperty("l1_constant", std::to_string(l1_mae_constant));
  RecordProperty("zncc_constant", std::to_string(zncc_mae_constant));
  RecordProperty("l1_gain", std::to_string(l1_mae));
  RecordProperty("zncc_gain", std::to_string(zncc_mae));
  std::cout << "MAE [rad] constant: l1 " << l1_mae_constant << " zncc "
            << zncc_mae_constant << "; gain: l1 " << l1_mae << " zncc "
            << zncc_mae << std::endl;
  EXPECT_GT(l1_mae, 2.0 * zncc_mae);
  EXPECT_LT(zncc_mae, 1.5 * zncc_mae_constant);
}

TEST(ElevationSweepTest, BadOptionsNameTheField) {
  std::string error;
  ElevationSweepOptions options;
  options.zncc_radius = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_EQ(error, "zncc_radius = 0 must be >= 1");
  options = ElevationSweepOptions();
  options.zncc_min_share = 0.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_EQ(error, "zncc_min_share = 0.000000 must be in (0, 1]");
  options = ElevationSweepOptions();
  options.cost = static_cast<SweepCost>(7);
  EXPECT_FALSE(options.Check(&error));
  EXPECT_EQ(error, "cost = 7 is not a SweepCost");
}

TEST(ElevationSweepTest, CostNamesRoundTrip) {
  for (SweepCost cost : {SweepCost::kL1, SweepCost::kZncc}) {
    SweepCost parsed;
    std::string error;
    ASSERT_TRUE(SweepCostFromString(ToString(cost), &parsed, &error)) << error;
    EXPECT_EQ(parsed, cost);
  }
  SweepCost parsed;
  std::string error;
  EXPECT_FALSE(SweepCostFromString("census", &parsed, &error));
  EXPECT_EQ(error, "sweep_cost = 'census' must be 'l1' or 'zncc'");
}

}  // namespace
}  // namespace fls3d
