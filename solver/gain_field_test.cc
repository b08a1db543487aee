#include "solver/gain_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace fls3d {
namespace {

// A smooth known field (bilinear in row and column, so the model can hold it
// exactly), textured samples, and a fifth of the samples spoiled: warped
// outside the source's signal (x = 0) or misregistered (random x).
TEST(GainFieldTest, RecoversASmoothFieldDespiteOutliers) {
  const int rows = 200, cols = 60;
  auto truth = [&](double i, double j) {
    return 1.2 - 0.3 * i / (rows - 1) + 0.1 * j / (cols - 1);
  };
  std::mt19937 random(5);
  std::uniform_real_distribution<double> texture(0.1, 0.9);
  std::vector<GainSample> samples;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const double x = texture(random);
      GainSample s{static_cast<float>(i), static_cast<float>(j),
                   static_cast<float>(truth(i, j) * x), static_cast<float>(x)};
      const int kind = (i * cols + j) % 10;
      if (kind == 0) s.warped = 0.0f;                    // outside the signal
      if (kind == 1) s.warped = float(texture(random));  // misregistered
      samples.push_back(s);
    }
  }
  GainFieldOptions options;
  options.range_nodes = 3;
  options.azimuth_nodes = 2;
  GainField field(options, rows, cols);
  field.Fit(samples);
  for (int i = 0; i < rows; i += 33) {
    for (int j = 0; j < cols; j += 13) {
      EXPECT_NEAR(field.Gain(i, j), truth(i, j), 0.02) << i << " " << j;
    }
  }
  // Without the robust passes the misregistered samples pull it off.
  options.robust_passes = 1;
  options.min_intensity = 0.0;
  GainField naive(options, rows, cols);
  naive.Fit(samples);
  EXPECT_GT(std::abs(naive.Gain(0, 0) - truth(0, 0)), 0.05);
}

TEST(GainFieldTest, PriorKeepsNodesWithoutSignalAtOne) {
  GainFieldOptions options;
  GainField field(options, 100, 40);
  // Signal only in the first rows, gain 1.5 there.
  std::vector<GainSample> samples;
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 40; ++j) {
      samples.push_back({float(i), float(j), 0.75f, 0.5f});
    }
  }
  field.Fit(samples);
  EXPECT_NEAR(field.Gain(99, 20), 1.0, 1e-9);
  EXPECT_GT(field.Gain(0, 20), 1.2);
  EXPECT_LT(field.Gain(0, 20), 1.5);  // shrunk towards 1 by the prior
  field.Fit({});
  EXPECT_EQ(field.Gain(0, 0), 1.0);
}

TEST(GainFieldTest, CheckNamesTheField) {
  GainFieldOptions options;
  std::string error;
  EXPECT_TRUE(options.Check(&error));
  options.prior_samples = -1.0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("prior_samples"), std::string::npos);
  options = GainFieldOptions();
  options.robust_passes = 0;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_NE(error.find("robust_passes"), std::string::npos);
}

}  // namespace
}  // namespace fls3d
