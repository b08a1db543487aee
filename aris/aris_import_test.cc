#include "aris/aris_import.h"

#include <gtest/gtest.h>

#include <cmath>

#include "aris/tum_poses.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

const std::string kSamplePath =
    std::string(FLS3D_TEST_DATA_DIR) + "/aris/sample.aris";

// Tests that write files: in a temporary folder of their own, removed after.
class ArisImportFiles : public TempDirTest {};
class TumPoses : public TempDirTest {};

TEST(ArisImport, FrameNamesAndRangeWindow) {
  EXPECT_EQ(ArisFrameName(0), "frame_000000");
  EXPECT_EQ(ArisFrameName(1234567), "frame_1234567");
  ArisFrameHeader h;
  h.samples_per_beam = 100;
  h.sample_period_us = 10;
  h.sample_start_delay_us = 1000;
  h.sound_speed_mps = 1500.0f;
  double lo, hi;
  ArisRangeWindow(h, &lo, &hi);
  // Sample i at 0.75 + i·0.0075 m is the centre of row i.
  EXPECT_NEAR(lo, 0.75 - 0.00375, 1e-12);
  EXPECT_NEAR(hi, lo + 100 * 0.0075, 1e-12);
  SonarGeometry g;
  g.range_min_m = lo;
  g.range_max_m = hi;
  g.num_range_bins = 100;
  g.num_beams = 2;
  g.azimuth_fov_deg = 10;
  const SonarModel model(g);
  for (int i : {0, 37, 99}) {
    EXPECT_NEAR(model.RangeOfRow(static_cast<double>(i)),
                h.window_start_m() + i * h.sample_length_m(), 1e-12);
  }
}

TEST(ArisImport, ResampleKeepsTheRangeOfEveryRow) {
  // A linear ramp in range resamples exactly (bilinear), so row k of the
  // result holds the ramp's value at its own centre range.
  const int rows = 40, cols = 3, bins = 16;
  Image image(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) image(i, j) = 0.01f * i + 0.1f * j;
  }
  const Image out = ResampleRangeBins(image, bins);
  ASSERT_EQ(out.rows(), bins);
  ASSERT_EQ(out.cols(), cols);
  for (int k = 0; k < bins; ++k) {
    const double source_row = (k + 0.5) * rows / bins - 0.5;
    for (int j = 0; j < cols; ++j) {
      EXPECT_NEAR(out(k, j), 0.01 * source_row + 0.1 * j, 1e-6);
    }
  }
  // Same number of bins: the identity.
  const Image same = ResampleRangeBins(image, rows);
  for (int i = 0; i < rows; ++i) EXPECT_FLOAT_EQ(same(i, 1), image(i, 1));
}

TEST(ArisImport, PlanOfTheSample) {
  ArisImportOptions options;
  ArisImportPlan plan;
  std::string error;
  ASSERT_TRUE(PlanArisImport(kSamplePath, options, &plan, &error)) << error;
  EXPECT_EQ(plan.frames.size(), 6u);
  EXPECT_EQ(plan.model, ArisModel::kAris1800);
  EXPECT_EQ(plan.sonar.num_beams, 48);
  EXPECT_EQ(plan.sonar.num_range_bins, 2000);
  EXPECT_EQ(plan.sonar.beam_angles_deg.size(), 48u);
  EXPECT_NEAR(plan.sonar.range_min_m, 3.30 - 0.005, 0.01);
  EXPECT_NEAR(plan.sonar.range_max_m, 23.40, 0.01);
  EXPECT_NEAR(plan.sonar.azimuth_fov_deg, 2 * 13.7893, 1e-9);
  EXPECT_DOUBLE_EQ(plan.sonar.elevation_aperture_deg, 14.0);
  EXPECT_TRUE(plan.placeholder_poses);
  EXPECT_EQ(plan.poses.front().name, "frame_000000");
  EXPECT_EQ(plan.poses.back().name, "frame_000005");
  bool warned = false;
  for (const std::string& w : plan.warnings) {
    warned = warned || w.find("real poses") != std::string::npos;
  }
  EXPECT_TRUE(warned);

  options.range_bins = 512;
  options.begin_frame = 2;
  options.end_frame = 5;
  options.elevation_aperture_deg = 12.0;
  ASSERT_TRUE(PlanArisImport(kSamplePath, options, &plan, &error)) << error;
  EXPECT_EQ(plan.frames.size(), 3u);
  EXPECT_EQ(plan.poses.front().name, "frame_000002");
  EXPECT_EQ(plan.sonar.num_range_bins, 512);
  EXPECT_DOUBLE_EQ(plan.sonar.elevation_aperture_deg, 12.0);
}

TEST(ArisImport, BadOptionsAreErrorsNamingTheFlag) {
  ArisImportPlan plan;
  std::string error;
  ArisImportOptions options;
  options.end_frame = 7;
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("--frames"), std::string::npos) << error;
  options = ArisImportOptions();
  options.begin_frame = 3;
  options.end_frame = 3;
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("--frames"), std::string::npos) << error;
  options = ArisImportOptions();
  options.range_bins = 1;
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("--range-bins"), std::string::npos) << error;
  options.range_bins = 1000000000;  // issue 21, case 7: bounded up front
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("in [2, 16384]"), std::string::npos) << error;
  options = ArisImportOptions();
  options.model = "3000";
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("ARIS 3000"), std::string::npos) << error;
  options = ArisImportOptions();
  options.beam_table_path =
      std::string(FLS3D_TEST_DATA_DIR) + "/aris/beam_angles_ARIS3000_64.csv";
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("64 beams"), std::string::npos) << error;
  options = ArisImportOptions();
  options.elevation_aperture_deg = 95;
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("--elevation-aperture-deg"), std::string::npos) << error;
}

TEST_F(ArisImportFiles, PosesAreMatchedByNearestTime) {
  ArisImportPlan plan;
  std::string error;
  ASSERT_TRUE(PlanArisImport(kSamplePath, ArisImportOptions(), &plan, &error))
      << error;
  // One pose 10 ms after each frame, translated by the frame number.
  std::string text = "# timestamp tx ty tz qx qy qz qw\n";
  for (size_t k = 0; k < plan.frames.size(); ++k) {
    char line[128];
    std::snprintf(line, sizeof(line), "%.6f %zu 0 0 0 0 0 1\n",
                  plan.frames[k].frame_time_s() + 0.01, k);
    text += line;
  }
  const std::string poses = WriteText("poses.tum", text);
  ArisImportOptions options;
  options.poses_path = poses;
  ASSERT_TRUE(PlanArisImport(kSamplePath, options, &plan, &error)) << error;
  EXPECT_FALSE(plan.placeholder_poses);
  for (size_t k = 0; k < plan.poses.size(); ++k) {
    EXPECT_DOUBLE_EQ(plan.poses[k].world_from_sonar.translation.x(),
                     static_cast<double>(k));
  }
  options.pose_tolerance_s = 0.005;
  EXPECT_FALSE(PlanArisImport(kSamplePath, options, &plan, &error));
  EXPECT_NE(error.find("no pose within"), std::string::npos) << error;
  EXPECT_NE(error.find("frame_000000"), std::string::npos) << error;
  EXPECT_NE(error.find(poses), std::string::npos) << error;
}

TEST_F(TumPoses, ParsesAndRejectsBadLines) {
  std::vector<TimedPose> poses;
  std::string error;
  const std::string good = WriteText(
      "good.tum",
      "# comment\n1.0 1 2 3 0 0 0 1\n\n2.5 0 0 0 0 0 0.7071068 0.7071068\n");
  ASSERT_TRUE(ReadTumPoses(good, &poses, &error)) << error;
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_DOUBLE_EQ(poses[0].world_from_sonar.translation.z(), 3.0);
  EXPECT_NEAR(poses[1].world_from_sonar.rotation.norm(), 1.0, 1e-15);
  EXPECT_EQ(NearestPose(poses, 1.7, 1.0), 0);
  EXPECT_EQ(NearestPose(poses, 1.8, 1.0), 1);
  EXPECT_EQ(NearestPose(poses, 0.5, 0.4), -1);
  EXPECT_EQ(NearestPose(poses, 9.0, 1.0), -1);

  const std::string short_line =
      WriteText("short.tum", "1.0 1 2 3 0 0 0 1\n2.0 1 2 3 0 0 0\n");
  EXPECT_FALSE(ReadTumPoses(short_line, &poses, &error));
  EXPECT_NE(error.find("short.tum:2"), std::string::npos) << error;
  const std::string norm = WriteText("norm.tum", "1.0 1 2 3 0 0 0 2\n");
  EXPECT_FALSE(ReadTumPoses(norm, &poses, &error));
  EXPECT_NE(error.find("quaternion"), std::string::npos) << error;
  const std::string order =
      WriteText("order.tum", "2.0 1 2 3 0 0 0 1\n1.0 1 2 3 0 0 0 1\n");
  EXPECT_FALSE(ReadTumPoses(order, &poses, &error));
  EXPECT_NE(error.find("order.tum:2"), std::string::npos) << error;
  const std::string empty = WriteText("empty.tum", "# nothing\n");
  EXPECT_FALSE(ReadTumPoses(empty, &poses, &error));
  EXPECT_NE(error.find("no poses"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
