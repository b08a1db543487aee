#include "aris/aris_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace fls3d {
namespace {

const std::string kSamplePath =
    std::string(FLS3D_TEST_DATA_DIR) + "/aris/sample.aris";

// Facts of sample.aris (testdata/aris/README.md).
constexpr int kBeams = 48;
constexpr int kSamples = 2000;
constexpr int kFrames = 6;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

// A fresh folder per test for patched copies of sample.aris.
class ArisFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    bytes_ = ReadBytes(kSamplePath);
    ASSERT_EQ(bytes_.size(), 583168u) << kSamplePath;
    std::string pattern = ::testing::TempDir() + "/aris_test_XXXXXX";
    ASSERT_NE(::mkdtemp(&pattern[0]), nullptr);
    folder_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = folder_ + "/" + name;
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path;
  }

  static void PatchU32(std::string* bytes, size_t offset, uint32_t value) {
    for (int i = 0; i < 4; ++i) {
      (*bytes)[offset + i] = static_cast<char>((value >> (8 * i)) & 0xFF);
    }
  }
  static void PatchF32(std::string* bytes, size_t offset, float value) {
    uint32_t bits;
    std::memcpy(&bits, &value, sizeof(bits));
    PatchU32(bytes, offset, bits);
  }
  // The README's formula, written independently of the reader.
  static size_t FrameOffset(int frame) {
    return 1024 + static_cast<size_t>(frame) * (1024 + kBeams * kSamples);
  }

  std::string bytes_;
  std::string folder_;
};

TEST(ArisBeamsFromPingMode, MapsEveryModeAndRejectsOthers) {
  EXPECT_EQ(ArisBeamsFromPingMode(0), 0);
  EXPECT_EQ(ArisBeamsFromPingMode(1), 48);
  EXPECT_EQ(ArisBeamsFromPingMode(2), 48);
  EXPECT_EQ(ArisBeamsFromPingMode(3), 96);
  EXPECT_EQ(ArisBeamsFromPingMode(5), 96);
  EXPECT_EQ(ArisBeamsFromPingMode(6), 64);
  EXPECT_EQ(ArisBeamsFromPingMode(8), 64);
  EXPECT_EQ(ArisBeamsFromPingMode(9), 128);
  EXPECT_EQ(ArisBeamsFromPingMode(12), 128);
  EXPECT_EQ(ArisBeamsFromPingMode(13), 0);
  EXPECT_EQ(ArisBeamsFromPingMode(0xFFFFFFFFu), 0);
}

TEST_F(ArisFileTest, SampleLayoutAndGeometry) {
  ArisFile file;
  std::string error;
  ASSERT_TRUE(OpenArisFile(kSamplePath, &file, &error)) << error;
  EXPECT_EQ(file.num_frames, kFrames);
  EXPECT_EQ(file.num_beams, kBeams);
  EXPECT_EQ(file.samples_per_beam, kSamples);
  EXPECT_EQ(file.ping_mode, 1u);
  EXPECT_FALSE(file.truncated_last_frame);
  EXPECT_EQ(file.frame_bytes, 1024u + kBeams * kSamples);
  for (int k = 0; k < kFrames; ++k) {
    ArisFrameHeader h;
    ASSERT_TRUE(ReadArisFrameHeader(file, k, &h, &error)) << error;
    EXPECT_EQ(h.position, k);
    EXPECT_EQ(h.num_beams, kBeams);
    EXPECT_EQ(h.sample_period_us, 14u);
    EXPECT_EQ(h.sample_start_delay_us, 4593u);
    EXPECT_NEAR(h.sound_speed_mps, 1435.93, 0.01);
    EXPECT_EQ(h.large_lens, 1u);
    EXPECT_EQ(h.reordered_samples, 1u);
    // README: range about 3.30 m to 23.40 m.
    const double first = h.window_start_m();
    const double last = first + (kSamples - 1) * h.sample_length_m();
    EXPECT_NEAR(first, 4593e-6 * 1435.93 / 2, 1e-4);
    EXPECT_NEAR(first, 3.30, 0.01);
    EXPECT_NEAR(last, 23.40, 0.02);
    EXPECT_NEAR(h.sample_length_m(), 14e-6 * 1435.93 / 2, 1e-6);
    EXPECT_GT(h.frame_time_us, 1000000000ull * 1000000ull);  // after 2001
  }
}

TEST_F(ArisFileTest, PixelsAreTheFileBytesWithBeamsReversed) {
  ArisFile file;
  std::string error;
  ASSERT_TRUE(OpenArisFile(kSamplePath, &file, &error)) << error;
  for (int frame : {0, 3, kFrames - 1}) {
    Image image;
    ASSERT_TRUE(ReadArisFrameImage(file, frame, &image, &error)) << error;
    ASSERT_EQ(image.rows(), kSamples);
    ASSERT_EQ(image.cols(), kBeams);
    const size_t data = FrameOffset(frame) + 1024;
    int mismatches = 0;
    for (int s = 0; s < kSamples; ++s) {
      for (int j = 0; j < kBeams; ++j) {
        // Sample-major; column j is ARIS beam 47 - j.
        const size_t offset =
            data + static_cast<size_t>(s) * kBeams + (kBeams - 1 - j);
        const float expected =
            static_cast<unsigned char>(bytes_[offset]) / 255.0f;
        if (image(s, j) != expected) ++mismatches;
      }
    }
    EXPECT_EQ(mismatches, 0) << "frame " << frame;
  }
  // A few spot checks that the reversal is not a no-op on this data.
  Image image;
  ASSERT_TRUE(ReadArisFrameImage(file, 0, &image, &error)) << error;
  int differing = 0;
  for (int s = 0; s < kSamples; ++s) {
    if (image(s, 0) != image(s, kBeams - 1)) ++differing;
  }
  EXPECT_GT(differing, 100);
  EXPECT_EQ(image(1000, 0),
            static_cast<unsigned char>(
                bytes_[FrameOffset(0) + 1024 + 1000 * kBeams + 47]) /
                255.0f);
}

TEST_F(ArisFileTest, BadFileSignatureIsAnError) {
  PatchU32(&bytes_, 0, 0x12345678);
  const std::string path = Write("bad_signature.aris", bytes_);
  ArisFile file;
  std::string error;
  EXPECT_FALSE(OpenArisFile(path, &file, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("signature"), std::string::npos) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST_F(ArisFileTest, BadFrameSignatureNamesTheFrame) {
  PatchU32(&bytes_, FrameOffset(2) + 12, 0);
  const std::string path = Write("bad_frame_signature.aris", bytes_);
  ArisFile file;
  std::string error;
  ASSERT_TRUE(OpenArisFile(path, &file, &error)) << error;
  ArisFrameHeader h;
  EXPECT_TRUE(ReadArisFrameHeader(file, 1, &h, &error)) << error;
  EXPECT_FALSE(ReadArisFrameHeader(file, 2, &h, &error));
  EXPECT_NE(error.find("frame 2"), std::string::npos) << error;
  EXPECT_NE(error.find("Version"), std::string::npos) << error;
}

TEST_F(ArisFileTest, UnknownPingModeIsAnError) {
  PatchU32(&bytes_, FrameOffset(0) + 436, 13);
  const std::string path = Write("ping_mode.aris", bytes_);
  ArisFile file;
  std::string error;
  EXPECT_FALSE(OpenArisFile(path, &file, &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("frame 0"), std::string::npos) << error;
  EXPECT_NE(error.find("PingMode 13"), std::string::npos) << error;
}

TEST_F(ArisFileTest, ChangedPingModeInALaterFrameIsAnError) {
  PatchU32(&bytes_, FrameOffset(4) + 436, 3);  // valid, but 96 beams
  const std::string path = Write("ping_mode_4.aris", bytes_);
  ArisFile file;
  std::string error;
  ASSERT_TRUE(OpenArisFile(path, &file, &error)) << error;
  ArisFrameHeader h;
  EXPECT_FALSE(ReadArisFrameHeader(file, 4, &h, &error));
  EXPECT_NE(error.find("frame 4: PingMode 3"), std::string::npos) << error;
}

TEST_F(ArisFileTest, TruncatedHeadersAreErrors) {
  ArisFile file;
  std::string error;
  const std::string empty = Write("empty.aris", "");
  EXPECT_FALSE(OpenArisFile(empty, &file, &error));
  EXPECT_NE(error.find("file header truncated"), std::string::npos) << error;

  const std::string short_header = Write("short.aris", bytes_.substr(0, 700));
  EXPECT_FALSE(OpenArisFile(short_header, &file, &error));
  EXPECT_NE(error.find(short_header), std::string::npos) << error;
  EXPECT_NE(error.find("file header truncated"), std::string::npos) << error;

  const std::string short_frame =
      Write("short_frame.aris", bytes_.substr(0, 1024 + 500));
  EXPECT_FALSE(OpenArisFile(short_frame, &file, &error));
  EXPECT_NE(error.find("frame 0: frame header truncated"), std::string::npos)
      << error;

  const std::string no_frame =
      Write("no_frame.aris", bytes_.substr(0, 1024 + 1024 + 100));
  EXPECT_FALSE(OpenArisFile(no_frame, &file, &error));
  EXPECT_NE(error.find("no complete frame"), std::string::npos) << error;

  EXPECT_FALSE(OpenArisFile(folder_ + "/missing.aris", &file, &error));
  EXPECT_NE(error.find("missing.aris"), std::string::npos) << error;
  EXPECT_FALSE(OpenArisFile(folder_, &file, &error));
}

TEST_F(ArisFileTest, TruncatedLastFrameIsReportedAndSkipped) {
  const std::string path =
      Write("truncated.aris", bytes_.substr(0, bytes_.size() - 5000));
  ArisFile file;
  std::string error;
  ASSERT_TRUE(OpenArisFile(path, &file, &error)) << error;
  EXPECT_EQ(file.num_frames, kFrames - 1);
  EXPECT_TRUE(file.truncated_last_frame);
  EXPECT_EQ(file.trailing_bytes, file.frame_bytes - 5000);
  Image image;
  EXPECT_TRUE(ReadArisFrameImage(file, kFrames - 2, &image, &error)) << error;
  EXPECT_FALSE(ReadArisFrameImage(file, kFrames - 1, &image, &error));
  EXPECT_NE(error.find("no such frame"), std::string::npos) << error;
  ArisFrameHeader h;
  EXPECT_FALSE(ReadArisFrameHeader(file, kFrames - 1, &h, &error));
}

TEST_F(ArisFileTest, BadSoundSpeedIsAnError) {
  ArisFile file;
  std::string error;
  // Issue 21, case 13: 1e-30 and 3e38 m/s gave ranges of 1e-33 m and 1e36 m.
  for (float speed :
       {0.0f, -1500.0f, NAN, INFINITY, 1e-30f, 3e38f, 1299.0f, 1801.0f}) {
    std::string bytes = bytes_;
    PatchF32(&bytes, FrameOffset(0) + 464, speed);
    const std::string path = Write("speed.aris", bytes);
    EXPECT_FALSE(OpenArisFile(path, &file, &error)) << speed;
    EXPECT_NE(error.find("frame 0: SoundSpeed"), std::string::npos) << error;
  }
  // In a later frame: the file opens, that frame's header is an error.
  PatchF32(&bytes_, FrameOffset(5) + 464, 0.0f);
  const std::string path = Write("speed5.aris", bytes_);
  ASSERT_TRUE(OpenArisFile(path, &file, &error)) << error;
  ArisFrameHeader h;
  EXPECT_FALSE(ReadArisFrameHeader(file, 5, &h, &error));
  EXPECT_NE(error.find("frame 5: SoundSpeed"), std::string::npos) << error;
}

TEST_F(ArisFileTest, ZeroSamplesAndZeroSamplePeriodAreErrors) {
  ArisFile file;
  std::string error;
  std::string bytes = bytes_;
  PatchU32(&bytes, FrameOffset(0) + 468, 0);
  EXPECT_FALSE(OpenArisFile(Write("zero.aris", bytes), &file, &error));
  EXPECT_NE(error.find("SamplesPerBeam is 0"), std::string::npos) << error;

  bytes = bytes_;
  PatchU32(&bytes, FrameOffset(0) + 452, 0);
  EXPECT_FALSE(OpenArisFile(Write("period.aris", bytes), &file, &error));
  EXPECT_NE(error.find("SamplePeriod"), std::string::npos) << error;

  bytes = bytes_;
  PatchU32(&bytes, FrameOffset(0) + 516, 0);
  EXPECT_FALSE(OpenArisFile(Write("raw.aris", bytes), &file, &error));
  EXPECT_NE(error.find("ReorderedSamples"), std::string::npos) << error;
}

TEST_F(ArisFileTest, HugeDeclaredSizesAreSafe) {
  ArisFile file;
  std::string error;
  for (uint32_t samples : {0xFFFFFFFFu, 0x7FFFFFFFu, 44739243u, 44739242u}) {
    std::string bytes = bytes_;
    PatchU32(&bytes, FrameOffset(0) + 468, samples);
    EXPECT_FALSE(OpenArisFile(Write("huge.aris", bytes), &file, &error))
        << samples;
    EXPECT_NE(error.find("frame 0"), std::string::npos) << error;
  }
  // A plausible wrong size: the file opens with fewer, misaligned frames,
  // and the next header's signature check catches the misalignment.
  {
    std::string bytes = bytes_;
    PatchU32(&bytes, FrameOffset(0) + 468, 3000);
    ASSERT_TRUE(OpenArisFile(Write("misaligned.aris", bytes), &file, &error))
        << error;
    EXPECT_EQ(file.num_frames, 4);
    ArisFrameHeader h;
    EXPECT_FALSE(ReadArisFrameHeader(file, 1, &h, &error));
    EXPECT_NE(error.find("frame 1: frame header Version"), std::string::npos)
        << error;
  }
  // PingMode 12 (128 beams) × 4600 samples: the declared frame is larger
  // than the whole file.
  PatchU32(&bytes_, FrameOffset(0) + 436, 12);
  PatchU32(&bytes_, FrameOffset(0) + 468, 4600);
  EXPECT_FALSE(OpenArisFile(Write("wide.aris", bytes_), &file, &error));
  EXPECT_NE(error.find("no complete frame"), std::string::npos) << error;
}

}  // namespace
}  // namespace fls3d
