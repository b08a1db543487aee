#include "eval/frame_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace fls3d {
namespace {

// 16 range bins of 96 mm from 2 m, 8 beams over 30° (about 130 mm apart at
// 2 m): neighbouring pixels are far apart compared with the millimetre
// offsets below, so each point's nearest neighbour is its own counterpart.
SonarGeometry SmallSonar() {
  SonarGeometry g;
  g.num_range_bins = 16;
  g.num_beams = 8;
  return g;
}

std::map<std::string, double> ByName(const FrameMetrics& m) {
  std::map<std::string, double> values;
  for (const auto& [name, value] : MetricValues(m)) values[name] = value;
  return values;
}

// Truth 0.05 rad everywhere, prediction 0.0504 rad: MAE 0.0004 rad, and
// every point moves by the chord 2 r sin(δ/2) ≈ r δ, 0.82 mm at the nearest
// bin to 1.40 mm at the farthest. Rows 0-4 (r <= 2.432 m) are under 1 mm,
// rows 5-15 (r >= 2.528 m) over it: P = R = F = 5/16 at 1 mm, 1 at 3 mm.
TEST(FrameMetricsTest, AConstantElevationError) {
  const SonarModel sonar(SmallSonar());
  const Image truth(16, 8, 0.05f), predicted(16, 8, 0.0504f);
  FrameMetrics m;
  std::string error;
  ASSERT_TRUE(
      EvaluateFrame(sonar, "f", predicted, truth, EvalOptions(), &m, &error))
      << error;
  const double delta = double(0.0504f) - double(0.05f);
  EXPECT_EQ(m.frame, "f");
  EXPECT_EQ(m.elevation.num_pixels, 128);
  EXPECT_NEAR(m.elevation.mae_rad, delta, 1e-12);
  double mean_chord2 = 0.0;
  for (int i = 0; i < 16; ++i) {
    const double r = 2.0 + (i + 0.5) * (3.536 - 2.0) / 16;
    mean_chord2 += std::pow(2.0 * r * std::sin(delta / 2), 2) / 16;
  }
  EXPECT_NEAR(m.cloud.accuracy_m2, mean_chord2, 1e-15);
  EXPECT_NEAR(m.cloud.completeness_m2, mean_chord2, 1e-15);
  EXPECT_NEAR(m.cloud.chamfer, 500 * 2 * mean_chord2, 1e-12);
  ASSERT_EQ(m.cloud.fscores.size(), 2u);
  EXPECT_DOUBLE_EQ(m.cloud.fscores[0].precision, 5.0 / 16);
  EXPECT_DOUBLE_EQ(m.cloud.fscores[0].recall, 5.0 / 16);
  EXPECT_DOUBLE_EQ(m.cloud.fscores[0].fscore, 5.0 / 16);
  EXPECT_DOUBLE_EQ(m.cloud.fscores[1].fscore, 1.0);
  const std::map<std::string, double> v = ByName(m);
  EXPECT_DOUBLE_EQ(v.at("fscore_1mm"), 5.0 / 16);
  EXPECT_DOUBLE_EQ(v.at("recall_3mm"), 1.0);
  EXPECT_DOUBLE_EQ(v.at("coverage"), 1.0);
  EXPECT_NEAR(v.at("mae_rad"), delta, 1e-12);
}

// Half the beams unsolved (NaN): the MAE ignores them, the coverage and the
// recall show them. The truth points of a missing beam are ~130 mm from the
// nearest prediction, so they are outside every threshold.
TEST(FrameMetricsTest, UnsolvedPixelsLowerCoverageAndRecallNotTheMae) {
  const SonarModel sonar(SmallSonar());
  Image truth(16, 8, 0.05f), predicted(16, 8, 0.05f);
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 8; j += 2) predicted(i, j) = std::nanf("");
  }
  truth(0, 1) = std::nanf("");  // no truth here: its prediction is extra
  FrameMetrics m;
  std::string error;
  ASSERT_TRUE(
      EvaluateFrame(sonar, "f", predicted, truth, EvalOptions(), &m, &error));
  EXPECT_EQ(m.elevation.num_truth_pixels, 127);
  EXPECT_EQ(m.elevation.num_pixels, 63);
  EXPECT_EQ(m.elevation.mae_rad, 0.0);
  EXPECT_NEAR(m.elevation.coverage(), 63.0 / 127, 1e-12);
  EXPECT_EQ(m.cloud.num_predicted_points, 64);
  EXPECT_EQ(m.cloud.num_truth_points, 127);
  const FScore& f = m.cloud.fscores[1];  // 3 mm
  EXPECT_DOUBLE_EQ(f.precision, 63.0 / 64);
  EXPECT_DOUBLE_EQ(f.recall, 63.0 / 127);
  EXPECT_NEAR(f.fscore, 2 * f.precision * f.recall / (f.precision + f.recall),
              1e-15);
}

TEST(FrameMetricsTest, AMapOfTheWrongSizeIsAnError) {
  const SonarModel sonar(SmallSonar());
  FrameMetrics m;
  std::string error;
  EXPECT_FALSE(EvaluateFrame(sonar, "000007", Image(8, 16), Image(16, 8),
                             EvalOptions(), &m, &error));
  EXPECT_NE(error.find("frame 000007: predicted elevation map is 8x16"),
            std::string::npos)
      << error;
  EXPECT_FALSE(EvaluateFrame(sonar, "x", Image(16, 8), Image(), EvalOptions(),
                             &m, &error));
  EXPECT_NE(error.find("truth"), std::string::npos) << error;
}

TEST(FrameMetricsTest, CheckPrefixesTheCloudField) {
  EvalOptions options;
  options.cloud.chamfer_scale = -1;
  std::string error;
  EXPECT_FALSE(options.Check(&error));
  EXPECT_EQ(error.rfind("cloud.chamfer_scale", 0), 0u) << error;
}

// Mean and median over frames, skipping a frame where a metric is undefined
// (the chamfer distance of an empty prediction).
TEST(FrameMetricsTest, AggregatesMeanAndMedianOfDefinedValues) {
  const SonarModel sonar(SmallSonar());
  const Image truth(16, 8, 0.0f);
  std::vector<FrameMetrics> frames;
  for (float offset : {0.01f, 0.02f, 0.06f}) {
    FrameMetrics m;
    std::string error;
    ASSERT_TRUE(EvaluateFrame(sonar, "f", Image(16, 8, offset), truth,
                              EvalOptions(), &m, &error));
    frames.push_back(m);
  }
  FrameMetrics empty;
  std::string error;
  ASSERT_TRUE(EvaluateFrame(sonar, "e", Image(16, 8, std::nanf("")), truth,
                            EvalOptions(), &empty, &error));
  frames.push_back(empty);
  const std::vector<MetricAggregate> aggregate = AggregateMetrics(frames);
  ASSERT_EQ(aggregate.size(), MetricValues(frames[0]).size());
  std::map<std::string, MetricAggregate> by_name;
  for (const MetricAggregate& a : aggregate) by_name[a.name] = a;
  EXPECT_EQ(by_name.at("mae_rad").count, 3);
  EXPECT_NEAR(by_name.at("mae_rad").mean, 0.03, 1e-8);
  EXPECT_NEAR(by_name.at("mae_rad").median, 0.02, 1e-8);
  EXPECT_EQ(by_name.at("chamfer").count, 3);
  EXPECT_EQ(by_name.at("coverage").count, 4);
  EXPECT_NEAR(by_name.at("coverage").mean, 0.75, 1e-12);
  EXPECT_NEAR(by_name.at("coverage").median, 1.0, 1e-12);
  // The empty frame's f-score is 0 (nothing recalled) and counts.
  EXPECT_EQ(by_name.at("fscore_3mm").count, 4);
  EXPECT_TRUE(AggregateMetrics({}).empty());
}

}  // namespace
}  // namespace fls3d
