#include "io/sonar_json.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class SonarJsonTest : public TempDirTest {
 protected:
  // Parses `text` as dir/sonar.json and returns the error (empty on
  // success).
  std::string ParseError(const std::string& text) {
    const std::string path = WriteText("sonar.json", text);
    SonarGeometry geometry;
    std::string error;
    const bool ok = ReadSonarJson(path, &geometry, &error);
    EXPECT_EQ(ok, error.empty());
    if (!ok) {
      EXPECT_TRUE(Contains(error, path));
      EXPECT_TRUE(IsOneLine(error));
    }
    return error;
  }
};

const char kValid[] = R"({
  "range_min_m": 1.5,
  "range_max_m": 9.25,
  "num_range_bins": 400,
  "num_beams": 96,
  "azimuth_fov_deg": 28.8,
  "elevation_aperture_deg": 14
})";

// kValid with `key`'s value text replaced by `value` (or removed when
// `value` is empty).
std::string WithKey(const std::string& key, const std::string& value) {
  std::istringstream in(kValid);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("\"" + key + "\"") != std::string::npos) {
      if (value.empty()) continue;
      const bool comma = line.back() == ',';
      line = "  \"" + key + "\": " + value + (comma ? "," : "");
    }
    out += line + "\n";
  }
  // Removing the last key leaves a trailing comma; drop it.
  const size_t last_comma = out.rfind(",\n}");
  if (last_comma != std::string::npos) out.erase(last_comma, 1);
  return out;
}

void ExpectEqual(const SonarGeometry& a, const SonarGeometry& b) {
  EXPECT_EQ(a.range_min_m, b.range_min_m);
  EXPECT_EQ(a.range_max_m, b.range_max_m);
  EXPECT_EQ(a.num_range_bins, b.num_range_bins);
  EXPECT_EQ(a.num_beams, b.num_beams);
  EXPECT_EQ(a.azimuth_fov_deg, b.azimuth_fov_deg);
  EXPECT_EQ(a.elevation_aperture_deg, b.elevation_aperture_deg);
  EXPECT_EQ(a.beam_angles_deg, b.beam_angles_deg);
}

TEST_F(SonarJsonTest, ParsesEveryKey) {
  SonarGeometry geometry;
  std::string error;
  ASSERT_TRUE(ParseSonarJson(kValid, "test", &geometry, &error)) << error;
  EXPECT_EQ(geometry.range_min_m, 1.5);
  EXPECT_EQ(geometry.range_max_m, 9.25);
  EXPECT_EQ(geometry.num_range_bins, 400);
  EXPECT_EQ(geometry.num_beams, 96);
  EXPECT_EQ(geometry.azimuth_fov_deg, 28.8);
  EXPECT_EQ(geometry.elevation_aperture_deg, 14.0);
  EXPECT_TRUE(geometry.beam_angles_deg.empty());
}

TEST_F(SonarJsonTest, IgnoresUnknownKeysAndAcceptsIntegralFloats) {
  const std::string text =
      WithKey("num_beams", "96.0").insert(1, "\n  \"vendor\": {\"x\": [1]},");
  EXPECT_EQ(ParseError(text), "");
}

TEST_F(SonarJsonTest, RoundTripsWithoutBeamAngles) {
  SonarGeometry geometry;
  geometry.range_min_m = 0.7;
  geometry.range_max_m = 1.0 / 3.0 + 5.0;
  geometry.num_range_bins = 777;
  geometry.num_beams = 48;
  geometry.azimuth_fov_deg = 0.1 + 0.2;  // not a short decimal
  geometry.elevation_aperture_deg = 12.345678901234567;
  const std::string path = Path("sonar.json");
  std::string error;
  ASSERT_TRUE(WriteSonarJson(path, geometry, &error)) << error;
  EXPECT_FALSE(Contains(ReadText(path), "beam_angles_deg"));
  SonarGeometry read;
  ASSERT_TRUE(ReadSonarJson(path, &read, &error)) << error;
  ExpectEqual(read, geometry);
}

TEST_F(SonarJsonTest, RoundTripsWithBeamAngles) {
  SonarGeometry geometry;
  geometry.num_beams = 4;
  geometry.beam_angles_deg = {-10.0, -3.3333333333333335, 0.1, 9.999999};
  const std::string path = Path("sonar.json");
  std::string error;
  ASSERT_TRUE(WriteSonarJson(path, geometry, &error)) << error;
  SonarGeometry read;
  ASSERT_TRUE(ReadSonarJson(path, &read, &error)) << error;
  ExpectEqual(read, geometry);
}

// The real ARIS Explorer 3000 beam table (128 beams, column center_deg).
TEST_F(SonarJsonTest, RoundTripsArisBeamTable) {
  const std::string table_path =
      std::string(FLS3D_TEST_DATA_DIR) + "/aris/beam_angles_ARIS3000_128.csv";
  std::ifstream in(table_path);
  ASSERT_TRUE(in.good()) << table_path;
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  std::vector<std::string> header;
  {
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) header.push_back(field);
  }
  const auto column = std::find(header.begin(), header.end(), "center_deg");
  ASSERT_NE(column, header.end()) << line;
  const size_t index = column - header.begin();
  SonarGeometry geometry;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string field;
    for (size_t k = 0; k <= index; ++k) std::getline(fields, field, ',');
    geometry.beam_angles_deg.push_back(std::stod(field));
  }
  ASSERT_EQ(geometry.beam_angles_deg.size(), 128u);
  geometry.num_beams = 128;
  // The table's centres reach 15.0068 deg: its field of view is wider than
  // the default 30 (import-aris takes it from the table's edges).
  geometry.azimuth_fov_deg = 30.1;
  std::string error;
  ASSERT_TRUE(geometry.Check(&error)) << error;

  const std::string path = Path("sonar.json");
  ASSERT_TRUE(WriteSonarJson(path, geometry, &error)) << error;
  SonarGeometry read;
  ASSERT_TRUE(ReadSonarJson(path, &read, &error)) << error;
  ExpectEqual(read, geometry);
  EXPECT_EQ(read.beam_angles_deg.front(), -15.0068);
}

TEST_F(SonarJsonTest, MissingFile) {
  const std::string path = Path("sonar.json");
  SonarGeometry geometry;
  std::string error;
  EXPECT_FALSE(ReadSonarJson(path, &geometry, &error));
  EXPECT_TRUE(Contains(error, path));
  EXPECT_TRUE(IsOneLine(error));
}

TEST_F(SonarJsonTest, BadSyntax) {
  const std::string error = ParseError("{\n  \"range_min_m\": 1.5,\n}");
  EXPECT_TRUE(Contains(error, "invalid JSON"));
  EXPECT_TRUE(Contains(error, "line 3"));
}

TEST_F(SonarJsonTest, NotAnObject) {
  EXPECT_TRUE(Contains(ParseError("[1, 2]"), "expected a JSON object"));
}

TEST_F(SonarJsonTest, MissingKey) {
  EXPECT_TRUE(Contains(ParseError(WithKey("num_beams", "")),
                       "missing key 'num_beams'"));
  EXPECT_TRUE(Contains(ParseError(WithKey("elevation_aperture_deg", "")),
                       "missing key 'elevation_aperture_deg'"));
}

TEST_F(SonarJsonTest, StringForInteger) {
  const std::string error = ParseError(WithKey("num_beams", "\"96\""));
  EXPECT_TRUE(Contains(error, "key 'num_beams'"));
  EXPECT_TRUE(Contains(error, "\"96\""));
  EXPECT_TRUE(Contains(error, "expected an integer"));
}

TEST_F(SonarJsonTest, NonIntegerInteger) {
  const std::string error = ParseError(WithKey("num_beams", "12.5"));
  EXPECT_TRUE(Contains(error, "key 'num_beams'"));
  EXPECT_TRUE(Contains(error, "12.5"));
  EXPECT_TRUE(Contains(error, "not an integer"));
}

TEST_F(SonarJsonTest, IntegerOutOfIntRange) {
  const std::string error = ParseError(WithKey("num_range_bins", "9999999999"));
  EXPECT_TRUE(Contains(error, "key 'num_range_bins'"));
  EXPECT_TRUE(Contains(error, "9999999999"));
}

TEST_F(SonarJsonTest, BoolForNumber) {
  const std::string error = ParseError(WithKey("range_min_m", "true"));
  EXPECT_TRUE(Contains(error, "key 'range_min_m'"));
  EXPECT_TRUE(Contains(error, "boolean"));
}

TEST_F(SonarJsonTest, OutOfRangeValueNamesKeyAndValue) {
  EXPECT_TRUE(Contains(ParseError(WithKey("num_beams", "1")),
                       ": key 'num_beams': value 1 must be in [2, 4096]"));
  EXPECT_TRUE(Contains(ParseError(WithKey("range_min_m", "0")),
                       "key 'range_min_m': value 0 must be > 0"));
  EXPECT_TRUE(Contains(ParseError(WithKey("range_max_m", "1")),
                       "key 'range_max_m': value 1 must be > range_min_m"));
  EXPECT_TRUE(Contains(ParseError(WithKey("azimuth_fov_deg", "180")),
                       "key 'azimuth_fov_deg': value 180"));
  EXPECT_TRUE(Contains(ParseError(WithKey("elevation_aperture_deg", "-2")),
                       "key 'elevation_aperture_deg': value -2"));
}

// Issue 21, cases 7 and 18.
TEST_F(SonarJsonTest, SizesAreBoundedBeforeAnythingIsAllocated) {
  EXPECT_TRUE(Contains(ParseError(WithKey("num_range_bins", "1000000000")),
                       "key 'num_range_bins': value 1000000000 must be in "
                       "[2, 16384]"));
}

TEST_F(SonarJsonTest, ADuplicatedKeyIsRefused) {
  const std::string error =
      ParseError(WithKey("num_beams", "96, \"num_beams\": 48"));
  EXPECT_TRUE(Contains(error, "key 'num_beams': appears twice")) << error;
  // In a nested object too (nothing nested is read, but it is still JSON
  // that says two things).
  EXPECT_TRUE(Contains(
      ParseError(WithKey("num_beams", "96, \"x\": {\"a\": 1, \"a\": 2}")),
      "key 'a': appears twice"));
  // The same key in sibling objects is fine.
  EXPECT_EQ(ParseError(WithKey("num_beams",
                               "96, \"x\": {\"a\": 1}, \"y\": {\"a\": 2}")),
            "");
}

TEST_F(SonarJsonTest, BeamAnglesOutsideTheFieldOfViewAreRefused) {
  // azimuth_fov_deg 28.8: beam centres within +-14.4.
  const std::string error =
      ParseError(WithKey("num_beams", "3, \"beam_angles_deg\": [-1, 2, 20]"));
  EXPECT_TRUE(Contains(error,
                       "key 'beam_angles_deg[2]': value 20 must be "
                       "within +-azimuth_fov_deg/2 = 14.4"))
      << error;
  EXPECT_EQ(ParseError(WithKey("num_beams",
                               "3, \"beam_angles_deg\": [-14.4, 2, 14.4]")),
            "");
}

TEST_F(SonarJsonTest, BeamAnglesWrongCount) {
  const std::string error =
      ParseError(WithKey("num_beams", "3, \"beam_angles_deg\": [-1, 1]"));
  EXPECT_TRUE(Contains(error, "key 'beam_angles_deg'"));
  EXPECT_TRUE(Contains(error, "2 values"));
}

TEST_F(SonarJsonTest, BeamAnglesNotIncreasing) {
  const std::string error =
      ParseError(WithKey("num_beams", "3, \"beam_angles_deg\": [-1, 2, 2]"));
  EXPECT_TRUE(Contains(error, "key 'beam_angles_deg[2]': value 2"));
  EXPECT_TRUE(Contains(error, "strictly increasing"));
}

TEST_F(SonarJsonTest, BeamAnglesWrongType) {
  EXPECT_TRUE(
      Contains(ParseError(WithKey("num_beams", "2, \"beam_angles_deg\": 5")),
               "key 'beam_angles_deg': value 5 is a number, expected a list"));
  EXPECT_TRUE(Contains(
      ParseError(WithKey("num_beams", "2, \"beam_angles_deg\": [1, \"x\"]")),
      "key 'beam_angles_deg[1]': value \"x\" is a string"));
  EXPECT_TRUE(
      Contains(ParseError(WithKey("num_beams", "2, \"beam_angles_deg\": []")),
               "key 'beam_angles_deg': empty list"));
}

TEST_F(SonarJsonTest, WriteRefusesInvalidGeometry) {
  SonarGeometry geometry;
  geometry.num_range_bins = 0;
  const std::string path = Path("sonar.json");
  std::string error;
  EXPECT_FALSE(WriteSonarJson(path, geometry, &error));
  EXPECT_TRUE(Contains(error, path + ": key 'num_range_bins': value 0"));
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace fls3d
