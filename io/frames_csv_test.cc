#include "io/frames_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

class FramesCsvTest : public TempDirTest {
 protected:
  // Reads `text` as dir/frames.csv; on failure checks the message names the
  // file and is one line, and returns it.
  std::string ReadError(const std::string& text) {
    const std::string path = WriteText("frames.csv", text);
    std::vector<FramePose> frames;
    std::string error;
    if (ReadFramesCsv(path, &frames, &error)) return "";
    EXPECT_TRUE(Contains(error, path));
    EXPECT_TRUE(IsOneLine(error));
    return error;
  }
};

const char kHeader[] = "name,tx,ty,tz,qx,qy,qz,qw\n";

bool BitEqual(double a, double b) {
  return std::memcmp(&a, &b, sizeof(a)) == 0;
}

TEST_F(FramesCsvTest, ReadsPosesInOrder) {
  const std::string path =
      WriteText("frames.csv", std::string(kHeader) +
                                  "f0,1,2,3,0,0,0,1\n"
                                  "f1,-0.5,0,1e-3,0,0,0.70710678118654752,"
                                  "0.70710678118654752\n");
  std::vector<FramePose> frames;
  std::string error;
  ASSERT_TRUE(ReadFramesCsv(path, &frames, &error)) << error;
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].name, "f0");
  EXPECT_EQ(frames[0].world_from_sonar.translation, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(frames[0].world_from_sonar.rotation.w(), 1.0);
  EXPECT_EQ(frames[1].name, "f1");
  EXPECT_EQ(frames[1].world_from_sonar.translation.z(), 1e-3);
  // (qx, qy, qz, qw) order: a 90° turn about z maps x to y.
  const Eigen::Vector3d y =
      frames[1].world_from_sonar.rotation * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(y.y(), 1.0, 1e-15);
}

TEST_F(FramesCsvTest, RoundTripsBitExactly) {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 3.0);
  std::vector<FramePose> frames;
  for (int i = 0; i < 20; ++i) {
    FramePose frame;
    frame.name = "frame_" + std::to_string(i);
    Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
    q.normalize();
    frame.world_from_sonar = Rigid3d(
        q, Eigen::Vector3d(normal(rng), normal(rng) * 1e-9, normal(rng) * 1e9));
    frames.push_back(frame);
  }
  frames[0].world_from_sonar.translation.x() =
      std::numeric_limits<double>::denorm_min();
  const std::string path = Path("frames.csv");
  std::string error;
  ASSERT_TRUE(WriteFramesCsv(path, frames, &error)) << error;
  std::vector<FramePose> read;
  ASSERT_TRUE(ReadFramesCsv(path, &read, &error)) << error;
  ASSERT_EQ(read.size(), frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(read[i].name, frames[i].name);
    const Rigid3d& a = frames[i].world_from_sonar;
    const Rigid3d& b = read[i].world_from_sonar;
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(BitEqual(a.translation[k], b.translation[k])) << i;
    }
    for (int k = 0; k < 4; ++k) {
      EXPECT_TRUE(BitEqual(a.rotation.coeffs()[k], b.rotation.coeffs()[k]))
          << i;
    }
  }
}

TEST_F(FramesCsvTest, ToleratesCrlfBomExtraColumnsAndBlankLines) {
  const std::string text =
      "\xEF\xBB\xBFqw,name,extra,tx,ty,tz,qx,qy,qz\r\n"
      "1,a,zzz,1,2,3,0,0,0\r\n"
      "\r\n"
      " 1 , b ,, 4,5,6,0,0,0\r\n"
      "\r\n\r\n";
  const std::string path = WriteText("frames.csv", text);
  std::vector<FramePose> frames;
  std::string error;
  ASSERT_TRUE(ReadFramesCsv(path, &frames, &error)) << error;
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].name, "a");
  EXPECT_EQ(frames[1].name, "b");
  EXPECT_EQ(frames[1].world_from_sonar.translation, Eigen::Vector3d(4, 5, 6));
}

TEST_F(FramesCsvTest, NormalizesNearlyUnitQuaternion) {
  const std::string path =
      WriteText("frames.csv", std::string(kHeader) + "a,0,0,0,0,0,0,1.0009\n");
  std::vector<FramePose> frames;
  std::string error;
  ASSERT_TRUE(ReadFramesCsv(path, &frames, &error)) << error;
  EXPECT_NEAR(frames[0].world_from_sonar.rotation.norm(), 1.0, 1e-15);
  EXPECT_NEAR(frames[0].world_from_sonar.rotation.w(), 1.0, 1e-15);
}

TEST_F(FramesCsvTest, MissingFile) {
  const std::string path = Path("frames.csv");
  std::vector<FramePose> frames;
  std::string error;
  EXPECT_FALSE(ReadFramesCsv(path, &frames, &error));
  EXPECT_TRUE(Contains(error, path));
}

TEST_F(FramesCsvTest, EmptyFile) {
  EXPECT_TRUE(Contains(ReadError(""), "empty file"));
}

TEST_F(FramesCsvTest, NoFrames) {
  EXPECT_TRUE(Contains(ReadError(kHeader), "no frames"));
}

TEST_F(FramesCsvTest, MissingHeaderColumn) {
  const std::string error =
      ReadError("name,tx,ty,tz,qx,qy,qz\na,0,0,0,0,0,0\n");
  EXPECT_TRUE(Contains(error, "frames.csv:1: header is missing column 'qw'"));
}

TEST_F(FramesCsvTest, DuplicateHeaderColumn) {
  EXPECT_TRUE(Contains(ReadError("name,tx,tx,ty,tz,qx,qy,qz,qw\n"),
                       ":1: header names column 'tx' twice"));
}

TEST_F(FramesCsvTest, WrongFieldCount) {
  const std::string error = ReadError(std::string(kHeader) +
                                      "a,0,0,0,0,0,0,1\n"
                                      "b,0,0,0,0,0,1\n");
  EXPECT_TRUE(Contains(error, "frames.csv:3: expected 8 fields"));
  EXPECT_TRUE(Contains(error, "got 7"));
}

TEST_F(FramesCsvTest, NonNumericValue) {
  EXPECT_TRUE(Contains(
      ReadError(std::string(kHeader) + "a,0,0,0,0,0,0,1\nb,0,0,0,0,0,0,abc\n"),
      "frames.csv:3: column 'qw': 'abc' is not a number"));
  EXPECT_TRUE(Contains(ReadError(std::string(kHeader) + "a,1.5x,0,0,0,0,0,1\n"),
                       "frames.csv:2: column 'tx': '1.5x' is not a number"));
  EXPECT_TRUE(Contains(ReadError(std::string(kHeader) + "a,0,,0,0,0,0,1\n"),
                       "frames.csv:2: column 'ty': '' is not a number"));
}

TEST_F(FramesCsvTest, NanTranslation) {
  EXPECT_TRUE(Contains(ReadError(std::string(kHeader) + "a,0,nan,0,0,0,0,1\n"),
                       "frames.csv:2: column 'ty': 'nan' is not finite"));
  EXPECT_TRUE(
      Contains(ReadError(std::string(kHeader) + "a,0,0,1e999,0,0,0,1\n"),
               "frames.csv:2: column 'tz': '1e999' is not finite"));
}

TEST_F(FramesCsvTest, NonFiniteQuaternion) {
  EXPECT_TRUE(Contains(ReadError(std::string(kHeader) + "a,0,0,0,inf,0,0,1\n"),
                       "frames.csv:2: column 'qx': 'inf' is not finite"));
}

TEST_F(FramesCsvTest, NonUnitQuaternion) {
  const std::string error =
      ReadError(std::string(kHeader) + "a,0,0,0,0,0,0,1.002\n");
  EXPECT_TRUE(Contains(error, "frames.csv:2: columns 'qx,qy,qz,qw'"));
  EXPECT_TRUE(Contains(error, "(0, 0, 0, 1.002)"));
  EXPECT_TRUE(Contains(error, "norm"));
  EXPECT_TRUE(Contains(ReadError(std::string(kHeader) + "a,0,0,0,0,0,0,0\n"),
                       "has norm 0"));
}

TEST_F(FramesCsvTest, DuplicateFrameName) {
  const std::string error = ReadError(std::string(kHeader) +
                                      "a,0,0,0,0,0,0,1\n"
                                      "b,0,0,0,0,0,0,1\n"
                                      "a,0,0,0,0,0,0,1\n");
  EXPECT_TRUE(Contains(error, "frames.csv:4: column 'name'"));
  EXPECT_TRUE(Contains(error, "duplicate frame name 'a' (first on line 2)"));
}

TEST_F(FramesCsvTest, BadFrameName) {
  EXPECT_TRUE(Contains(ReadError(std::string(kHeader) + ",0,0,0,0,0,0,1\n"),
                       "frames.csv:2: column 'name': frame name '' is empty"));
  EXPECT_TRUE(
      Contains(ReadError(std::string(kHeader) + "../x,0,0,0,0,0,0,1\n"),
               "frames.csv:2: column 'name': frame name '../x' contains a "
               "path separator"));
}

TEST_F(FramesCsvTest, WriteRejectsUnreadableNames) {
  std::vector<FramePose> frames(1);
  frames[0].name = "a,b";
  const std::string path = Path("frames.csv");
  std::string error;
  EXPECT_FALSE(WriteFramesCsv(path, frames, &error));
  EXPECT_TRUE(Contains(error, path));
  EXPECT_TRUE(Contains(error, "'a,b'"));
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace fls3d

namespace fls3d {
namespace {

// docs/format_extensions.md: the optional navigation σ columns.
TEST_F(FramesCsvTest, ReadsTheNavigationSigmaColumns) {
  const std::string path =
      WriteText("frames.csv",
                "name,tx,ty,tz,qx,qy,qz,qw,trans_sigma_m,rot_sigma_deg\n"
                "f0,0,0,0,0,0,0,1,0.005,0.3\n"
                "f1,0,0,0,0,0,0,1,0.002,0.1\n");
  std::vector<FramePose> frames;
  std::string error;
  ASSERT_TRUE(ReadFramesCsv(path, &frames, &error)) << error;
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_NEAR(frames[0].rot_sigma_rad, 0.3 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(frames[0].trans_sigma_m, 0.005);
  EXPECT_NEAR(frames[1].rot_sigma_rad, 0.1 * M_PI / 180.0, 1e-15);
  EXPECT_EQ(frames[1].trans_sigma_m, 0.002);
}

TEST_F(FramesCsvTest, WithoutSigmaColumnsTheSigmaIsZero) {
  const std::string path =
      WriteText("frames.csv", std::string(kHeader) + "f0,0,0,0,0,0,0,1\n");
  std::vector<FramePose> frames;
  std::string error;
  ASSERT_TRUE(ReadFramesCsv(path, &frames, &error)) << error;
  EXPECT_EQ(frames[0].rot_sigma_rad, 0.0);
  EXPECT_EQ(frames[0].trans_sigma_m, 0.0);
}

TEST_F(FramesCsvTest, BadSigmaIsAnErrorNamingLineAndColumn) {
  const std::string header =
      "name,tx,ty,tz,qx,qy,qz,qw,rot_sigma_deg,trans_sigma_m\n";
  std::string error = ReadError(header + "f0,0,0,0,0,0,0,1,0.3,0.005\n" +
                                "f1,0,0,0,0,0,0,1,0,0.005\n");
  EXPECT_TRUE(Contains(error, ":3: column 'rot_sigma_deg'")) << error;
  EXPECT_TRUE(Contains(error, "(0, 30]")) << error;
  error = ReadError(header + "f0,0,0,0,0,0,0,1,0.3,11\n");
  EXPECT_TRUE(Contains(error, ":2: column 'trans_sigma_m'")) << error;
  error = ReadError(header + "f0,0,0,0,0,0,0,1,0.3,-1e-3\n");
  EXPECT_TRUE(Contains(error, "'trans_sigma_m'")) << error;
  error = ReadError(header + "f0,0,0,0,0,0,0,1,nan,0.005\n");
  EXPECT_TRUE(Contains(error, "'rot_sigma_deg'")) << error;
  error = ReadError(header + "f0,0,0,0,0,0,0,1,x,0.005\n");
  EXPECT_TRUE(Contains(error, "'rot_sigma_deg'")) << error;
  error = ReadError(
      "name,tx,ty,tz,qx,qy,qz,qw,rot_sigma_deg\n"
      "f0,0,0,0,0,0,0,1,0.3\n");
  EXPECT_TRUE(Contains(error, "'rot_sigma_deg' without 'trans_sigma_m'"))
      << error;
  error = ReadError(
      "name,tx,ty,tz,qx,qy,qz,qw,rot_sigma_deg,trans_sigma_m,rot_sigma_deg\n"
      "f0,0,0,0,0,0,0,1,0.3,0.005,0.3\n");
  EXPECT_TRUE(Contains(error, "'rot_sigma_deg' twice")) << error;
}

TEST_F(FramesCsvTest, SigmaRoundTripsAndIsAllOrNothingOnWrite) {
  std::vector<FramePose> frames(2);
  frames[0].name = "a";
  frames[1].name = "b";
  frames[0].rot_sigma_rad = 0.001;
  frames[0].trans_sigma_m = 0.004;
  frames[1].rot_sigma_rad = 0.002;
  frames[1].trans_sigma_m = 0.003;
  const std::string path = Path("out.csv");
  std::string error;
  ASSERT_TRUE(WriteFramesCsv(path, frames, &error)) << error;
  std::vector<FramePose> read;
  ASSERT_TRUE(ReadFramesCsv(path, &read, &error)) << error;
  ASSERT_EQ(read.size(), 2u);
  EXPECT_NEAR(read[0].rot_sigma_rad, 0.001, 1e-17);
  EXPECT_EQ(read[1].trans_sigma_m, 0.003);
  frames[1].trans_sigma_m = 0.0;  // one frame without: refused
  EXPECT_FALSE(WriteFramesCsv(path, frames, &error));
  EXPECT_TRUE(Contains(error, "'b'")) << error;
}

}  // namespace
}  // namespace fls3d
