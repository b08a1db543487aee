#include "writers/motion_verdict.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class MotionVerdictTest : public TempDirTest {
 protected:
  MotionVerdictTest() : sonar_(Geometry()) {
    twist_.rotation_rad.x() = DegToRad(8.0);
    twist_.translation_m.y() = 0.1;
    std::string error;
    EXPECT_TRUE(
        AnalyzeMotionObservability(sonar_, twist_, options_, &result_, &error))
        << error;
  }
  static SonarGeometry Geometry() {
    SonarGeometry g;
    g.num_range_bins = 96;
    g.num_beams = 24;
    return g;
  }
  SonarModel sonar_;
  Twist twist_;
  MotionObservabilityOptions options_;
  MotionObservability result_;
};

TEST_F(MotionVerdictTest, JsonHoldsVerdictThresholdsAndComponents) {
  const nlohmann::json j = nlohmann::json::parse(
      MotionVerdictJson(sonar_, twist_, options_, result_));
  EXPECT_EQ(j["verdict"], "effective");
  EXPECT_EQ(j["dominant_component"], "wx");
  EXPECT_NEAR(j["motion"]["wx_deg"].get<double>(), 8.0, 1e-12);
  EXPECT_NEAR(j["motion"]["ty_m"].get<double>(), 0.1, 1e-12);
  EXPECT_EQ(j["thresholds_px"]["degenerate_p90_below"], 0.1);
  EXPECT_EQ(j["thresholds_px"]["effective_p10_from"], 1.0);
  EXPECT_EQ(j["samples"]["elevation"], options_.elevation_samples);
  EXPECT_NEAR(j["sonar"]["elevation_aperture_deg"].get<double>(), 14.0, 1e-9);
  EXPECT_EQ(j["aperture_displacement_px"]["median"].get<double>(),
            result_.motion.median_px);
  EXPECT_EQ(j["local_sensitivity_px"]["max"].get<double>(),
            result_.motion.local_max_px);
  for (const char* c : {"tx", "ty", "tz", "wx", "wy", "wz"}) {
    ASSERT_TRUE(j["components"].contains(c)) << c;
  }
  EXPECT_EQ(j["components"]["ty"]["verdict"], "degenerate");
  EXPECT_EQ(j["components"]["wx"]["verdict"], "effective");
  EXPECT_EQ(
      j["components"]["wx"]["aperture_displacement_px"]["p10"].get<double>(),
      result_.components[3].p10_px);
}

TEST_F(MotionVerdictTest, ReportStartsWithTheVerdictLine) {
  const std::string report = MotionVerdictReport(options_, result_);
  EXPECT_EQ(report.rfind("verdict: effective (dominant component wx)\n", 0), 0u)
      << report;
  EXPECT_TRUE(Contains(report, "  wy     degenerate"));  // zero here
}

TEST_F(MotionVerdictTest, WritesBothFilesOrReportsThePath) {
  std::string error;
  ASSERT_TRUE(
      WriteMotionVerdict(dir_, sonar_, twist_, options_, result_, &error))
      << error;
  EXPECT_EQ(ReadText(Path("verdict.json")),
            MotionVerdictJson(sonar_, twist_, options_, result_));
  EXPECT_GT(std::filesystem::file_size(Path("motion_sensitivity.png")), 1000u);
  EXPECT_EQ(Entries(dir_).size(), 2u);  // no temporary files left

  EXPECT_FALSE(WriteMotionVerdict(Path("missing/folder"), sonar_, twist_,
                                  options_, result_, &error));
  EXPECT_TRUE(Contains(error, "missing/folder"));
}

}  // namespace
}  // namespace fls3d
