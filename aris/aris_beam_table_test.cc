#include "aris/aris_beam_table.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

namespace fls3d {
namespace {

const std::string kTableDir = std::string(FLS3D_TEST_DATA_DIR) + "/aris/";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

TEST(ArisBeamTable, BuiltInTablesEqualTheSoundMetricsFiles) {
  for (int beams : {48, 64, 96, 128}) {
    const std::string name = ArisBeamTableName(beams);
    ASSERT_FALSE(name.empty()) << beams;
    const char* text = BuiltInArisBeamTableText(name);
    ASSERT_NE(text, nullptr) << name;
    const std::string file_text = ReadText(kTableDir + name);
    ASSERT_FALSE(file_text.empty()) << kTableDir + name;
    EXPECT_EQ(std::string(text), file_text) << name;
    ArisBeamTable table;
    std::string error;
    ASSERT_TRUE(BuiltInArisBeamTable(beams, &table, &error)) << error;
    EXPECT_EQ(static_cast<int>(table.beams.size()), beams);
  }
  EXPECT_EQ(ArisBeamTableName(50), "");
  ArisBeamTable table;
  std::string error;
  EXPECT_FALSE(BuiltInArisBeamTable(50, &table, &error));
  EXPECT_NE(error.find("--beam-table"), std::string::npos) << error;
}

// Column j = ARIS beam (W-1-j), angle negated: increasing, right-most ARIS
// beam 0 on the positive (right) side.
TEST(ArisBeamTable, ColumnsAreBeamsReversedWithNegatedAngles) {
  ArisBeamTable table;
  std::string error;
  ASSERT_TRUE(ReadArisBeamTable(kTableDir + "beam_angles_ARIS3000_128.csv",
                                &table, &error))
      << error;
  ASSERT_EQ(table.beams.size(), 128u);
  EXPECT_DOUBLE_EQ(table.beams[0].center_deg, -15.0068);
  EXPECT_DOUBLE_EQ(table.beams[127].center_deg, 15.0156);
  SonarGeometry geometry;
  ASSERT_TRUE(ApplyArisBeamTable(table, 128, &geometry, &error)) << error;
  ASSERT_EQ(geometry.beam_angles_deg.size(), 128u);
  EXPECT_EQ(geometry.num_beams, 128);
  EXPECT_DOUBLE_EQ(geometry.beam_angles_deg[0], -15.0156);   // ARIS beam 127
  EXPECT_DOUBLE_EQ(geometry.beam_angles_deg[127], 15.0068);  // ARIS beam 0
  for (int j = 1; j < 128; ++j) {
    EXPECT_GT(geometry.beam_angles_deg[j], geometry.beam_angles_deg[j - 1]);
    EXPECT_DOUBLE_EQ(geometry.beam_angles_deg[j],
                     -table.beams[127 - j].center_deg);
  }
  EXPECT_NEAR(geometry.azimuth_fov_deg, 15.1306 + 15.1218, 1e-9);
  EXPECT_TRUE(geometry.Check(&error)) << error;
  EXPECT_FALSE(ApplyArisBeamTable(table, 64, &geometry, &error));
  EXPECT_NE(error.find("128 beams"), std::string::npos) << error;
}

TEST(ArisBeamTable, BadTablesAreErrorsNamingLineAndColumn) {
  ArisBeamTable table;
  std::string error;
  EXPECT_FALSE(ParseArisBeamTable("beam,center_deg,left_deg\n0,1,0\n", "t.csv",
                                  &table, &error));
  EXPECT_NE(error.find("right_deg"), std::string::npos) << error;
  EXPECT_FALSE(ParseArisBeamTable(
      "beam,center_deg,left_deg,right_deg\n0,-1,-2,0\n2,1,0,2\n", "t.csv",
      &table, &error));
  EXPECT_NE(error.find("t.csv:3"), std::string::npos) << error;
  EXPECT_FALSE(ParseArisBeamTable(
      "beam,center_deg,left_deg,right_deg\n0,1,0,2\n1,1,0,2\n", "t.csv", &table,
      &error));
  EXPECT_NE(error.find("strictly increasing"), std::string::npos) << error;
  EXPECT_FALSE(ParseArisBeamTable(
      "beam,center_deg,left_deg,right_deg\n0,-1,-2,0\n1,x,0,2\n", "t.csv",
      &table, &error));
  EXPECT_NE(error.find("center_deg"), std::string::npos) << error;
  EXPECT_FALSE(ParseArisBeamTable(
      "beam,center_deg,left_deg,right_deg\n0,-1,0,2\n1,1,0,2\n", "t.csv",
      &table, &error));
  EXPECT_NE(error.find("between"), std::string::npos) << error;
  EXPECT_FALSE(
      ParseArisBeamTable("beam,center_deg,left_deg,right_deg\n0,0,-1,1\n",
                         "t.csv", &table, &error));
  EXPECT_NE(error.find("at least 2"), std::string::npos) << error;
  EXPECT_FALSE(ReadArisBeamTable("/nonexistent/t.csv", &table, &error));
  EXPECT_NE(error.find("/nonexistent/t.csv"), std::string::npos) << error;
}

TEST(ArisModel, NamesBeamsAndApertures) {
  ArisModel model;
  ASSERT_TRUE(ParseArisModel("3000", &model));
  EXPECT_EQ(model, ArisModel::kAris3000);
  ASSERT_TRUE(ParseArisModel("ARIS1800", &model));
  EXPECT_EQ(model, ArisModel::kAris1800);
  ASSERT_TRUE(ParseArisModel("aris 1200", &model));
  EXPECT_EQ(model, ArisModel::kAris1200);
  EXPECT_FALSE(ParseArisModel("2000", &model));
  EXPECT_TRUE(ArisModelHasBeams(ArisModel::kAris1200, 48));
  EXPECT_FALSE(ArisModelHasBeams(ArisModel::kAris1200, 96));
  EXPECT_TRUE(ArisModelHasBeams(ArisModel::kAris1800, 96));
  EXPECT_FALSE(ArisModelHasBeams(ArisModel::kAris3000, 48));
  EXPECT_TRUE(ArisModelHasBeams(ArisModel::kAris3000, 128));
  EXPECT_EQ(ArisModelFromBeams(48), ArisModel::kAris1800);
  EXPECT_EQ(ArisModelFromBeams(64), ArisModel::kAris3000);
  EXPECT_EQ(ArisModelFromBeams(7), ArisModel::kUnknown);
  EXPECT_DOUBLE_EQ(ArisElevationApertureDeg(ArisModel::kAris3000), 14.0);
  EXPECT_DOUBLE_EQ(ArisElevationApertureDeg(ArisModel::kAris1800), 14.0);
}

}  // namespace
}  // namespace fls3d
