// End-to-end: `fls3d import-aris` turns the ARIS sample (testdata/aris) into a
// sequence that LoadSequence reads back, with the file's bytes as pixels
// (beams reversed), and rejects bad input with a one-line error and no
// output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/sequence.h"
#include "tests/cli_runner.h"

namespace fls3d {
namespace {

const std::string kSample =
    std::string(FLS3D_TEST_DATA_DIR) + "/aris/sample.aris";

int CountLines(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

bool IsEmptyOrMissing(const std::string& dir) {
  return !std::filesystem::exists(dir) || std::filesystem::is_empty(dir);
}

TEST(ImportArisCliTest, ImportsTheSample) {
  const std::string base = MakeTempDir("aris");
  const std::string seq = base + "/seq";
  const CliResult r =
      RunFls3d("import-aris --input " + kSample + " --output " + seq);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("48 beams"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2000 samples per beam"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("6 of 6 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("needs real poses"), std::string::npos) << r.err;

  Sequence sequence;
  std::string error;
  ASSERT_TRUE(LoadSequence(seq, &sequence, &error)) << error;
  ASSERT_EQ(sequence.frames.size(), 6u);
  EXPECT_EQ(sequence.frames[0].name, "frame_000000");
  EXPECT_EQ(sequence.sonar.num_beams, 48);
  EXPECT_EQ(sequence.sonar.num_range_bins, 2000);
  EXPECT_NEAR(sequence.sonar.range_min_m, 3.30, 0.02);
  EXPECT_NEAR(sequence.sonar.range_max_m, 23.40, 0.02);
  ASSERT_EQ(sequence.sonar.beam_angles_deg.size(), 48u);
  EXPECT_LT(sequence.sonar.beam_angles_deg.front(), 0.0);
  EXPECT_DOUBLE_EQ(sequence.sonar.elevation_aperture_deg, 14.0);
  EXPECT_EQ(sequence.triplets.size(), 4u);
  EXPECT_TRUE(std::filesystem::exists(seq + "/preview/frame_000005.png"));
  EXPECT_TRUE(std::filesystem::exists(seq + "/aris_frames.csv"));

  // Pixels are the file's bytes: frame 4, sample s, column j = beam 47 - j.
  const std::string bytes = ReadWholeFile(kSample);
  Image image;
  ASSERT_TRUE(LoadImage(sequence, "frame_000004", &image, &error)) << error;
  ASSERT_EQ(image.rows(), 2000);
  ASSERT_EQ(image.cols(), 48);
  const size_t data = 1024 + 4 * (1024 + 48 * 2000) + 1024;
  int mismatches = 0;
  for (int s = 0; s < 2000; s += 7) {
    for (int j = 0; j < 48; ++j) {
      const int byte =
          static_cast<unsigned char>(bytes[data + s * 48 + 47 - j]);
      if (std::lround(image(s, j) * 255.0) != byte) ++mismatches;
    }
  }
  EXPECT_EQ(mismatches, 0);
  std::filesystem::remove_all(base);
}

TEST(ImportArisCliTest, ResamplesAndSelectsFrames) {
  const std::string base = MakeTempDir("aris");
  const std::string seq = base + "/seq";
  const CliResult r = RunFls3d("import-aris --input " + kSample + " --output " +
                               seq + " --range-bins 512 --frames 1:4");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Sequence sequence;
  std::string error;
  ASSERT_TRUE(LoadSequence(seq, &sequence, &error)) << error;
  ASSERT_EQ(sequence.frames.size(), 3u);
  EXPECT_EQ(sequence.frames[0].name, "frame_000001");
  EXPECT_EQ(sequence.sonar.num_range_bins, 512);
  Image image;
  ASSERT_TRUE(LoadImage(sequence, "frame_000003", &image, &error)) << error;
  EXPECT_EQ(image.rows(), 512);
  EXPECT_EQ(image.cols(), 48);
  std::filesystem::remove_all(base);
}

TEST(ImportArisCliTest, BadInputFailsWithOneLineAndNoOutput) {
  const std::string dir = MakeTempDir("aris");
  const std::string bytes = ReadWholeFile(kSample);
  std::string bad_ping = bytes;
  bad_ping[1024 + 436] = 42;  // PingMode 42
  const std::string bad_path = dir + "/bad.aris";
  std::ofstream(bad_path, std::ios::binary) << bad_ping;
  const std::string cases[] = {
      "--input " + bad_path,
      "--input " + dir + "/missing.aris",
      "--input " + kSample + " --frames 4:9",
      "--input " + kSample + " --range-bins 1",
      // Issue 21, case 7: aborted, leaving empty folders behind.
      "--input " + kSample + " --range-bins 1000000000",
      "--input " + kSample + " --model 3000",
      "--input " + kSample + " --poses " + dir + "/missing.tum",
  };
  for (const std::string& args : cases) {
    const std::string seq = dir + "/seq";
    const CliResult r = RunFls3d("import-aris " + args + " --output " + seq);
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(CountLines(r.err), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_TRUE(IsEmptyOrMissing(seq)) << args;
  }
  // A non-empty output folder is refused and left as it was.
  const std::string busy = dir + "/busy";
  std::filesystem::create_directories(busy);
  std::ofstream(busy + "/keep.txt") << "x";
  const CliResult r =
      RunFls3d("import-aris --input " + kSample + " --output " + busy);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("not empty"), std::string::npos) << r.err;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(busy),
                          std::filesystem::directory_iterator()),
            1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fls3d
