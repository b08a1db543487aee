#include "io/png_image.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io/atomic_file.h"
#include "test_support/test_temp_dir.h"

namespace fls3d {
namespace {

// PNG files made independently of OpenCV (Python's zlib and struct), so that
// reading is not only checked against our own writer. Grey, no interlace.
// 8-bit, 1 x 3: 0, 51, 255.
const char kGrey8[] =
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52"
    "\x00\x00\x00\x03\x00\x00\x00\x01\x08\x00\x00\x00\x00\x3e\x8b\x4b"
    "\x68\x00\x00\x00\x0c\x49\x44\x41\x54\x78\x9c\x63\x60\x30\xfe\x0f"
    "\x00\x01\x69\x01\x33\xc4\xef\x2b\xf0\x00\x00\x00\x00\x49\x45\x4e"
    "\x44\xae\x42\x60\x82";
// 16-bit, 1 x 2: 13107, 65535.
const char kGrey16[] =
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52"
    "\x00\x00\x00\x02\x00\x00\x00\x01\x10\x00\x00\x00\x00\x81\xd9\xfc"
    "\x15\x00\x00\x00\x0d\x49\x44\x41\x54\x78\x9c\x63\x30\x36\xfe\xff"
    "\x1f\x00\x04\x67\x02\x65\x70\x78\xa4\x76\x00\x00\x00\x00\x49\x45"
    "\x4e\x44\xae\x42\x60\x82";
// 16-bit, 1 x 3: 0, 1, 40000.
const char kMask16[] =
    "\x89\x50\x4e\x47\x0d\x0a\x1a\x0a\x00\x00\x00\x0d\x49\x48\x44\x52"
    "\x00\x00\x00\x03\x00\x00\x00\x01\x10\x00\x00\x00\x00\x6e\x1b\x97"
    "\x2b\x00\x00\x00\x0f\x49\x44\x41\x54\x78\x9c\x63\x60\x60\x60\x60"
    "\x9c\xe3\x00\x00\x01\x82\x00\xde\x0f\x35\xe2\x38\x00\x00\x00\x00"
    "\x49\x45\x4e\x44\xae\x42\x60\x82";

template <size_t N>
std::string Bytes(const char (&literal)[N]) {
  return std::string(literal, N - 1);
}

// The IHDR fields of a PNG file: width, height, bit depth, colour type
// (0 grey, 2 RGB).
struct PngHeader {
  int width = 0, height = 0, bit_depth = 0, colour_type = -1;
};
PngHeader ReadHeader(const std::string& bytes) {
  PngHeader header;
  if (bytes.size() < 26 || bytes.compare(12, 4, "IHDR") != 0) return header;
  auto u32 = [&](size_t at) {
    int v = 0;
    for (size_t i = 0; i < 4; ++i) {
      v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
    }
    return v;
  };
  header.width = u32(16);
  header.height = u32(20);
  header.bit_depth = static_cast<unsigned char>(bytes[24]);
  header.colour_type = static_cast<unsigned char>(bytes[25]);
  return header;
}

class PngImageTest : public TempDirTest {
 protected:
  std::string ReadImageError(const std::string& path, int rows = 0,
                             int cols = 0) {
    Image image;
    std::string error;
    if (ReadPngImage(path, rows, cols, &image, &error)) return "";
    EXPECT_TRUE(Contains(error, path));
    EXPECT_TRUE(IsOneLine(error));
    return error;
  }

  // A 3-channel PNG written through the picture writer.
  std::string WriteColour(const std::string& name) {
    const std::string path = Path(name);
    std::string error;
    EXPECT_TRUE(WritePngRgb(path, 4, 5, std::vector<uint8_t>(60, 7), &error))
        << error;
    return path;
  }
};

// Every level of the type, so that the round trip is checked exactly.
Image AllLevels(int rows, int cols, int max_level) {
  Image image(rows, cols);
  for (size_t i = 0; i < image.size(); ++i) {
    image.data()[i] = static_cast<float>(
        static_cast<double>((i * 37) % (max_level + 1)) / max_level);
  }
  return image;
}

TEST_F(PngImageTest, SixteenBitRoundTripsExactly) {
  const Image image = AllLevels(300, 257, 65535);
  const std::string path = Path("image.png");
  std::string error;
  ASSERT_TRUE(WritePngImage(path, image, 16, &error)) << error;
  const PngHeader header = ReadHeader(ReadText(path));
  EXPECT_EQ(header.bit_depth, 16);
  EXPECT_EQ(header.colour_type, 0);
  EXPECT_EQ(header.width, 257);
  EXPECT_EQ(header.height, 300);
  Image read;
  ASSERT_TRUE(ReadPngImage(path, 300, 257, &read, &error)) << error;
  ASSERT_EQ(read.rows(), 300);
  ASSERT_EQ(read.cols(), 257);
  EXPECT_EQ(read.values(), image.values());
  EXPECT_EQ(Entries(dir_), std::vector<std::string>{"image.png"});
}

TEST_F(PngImageTest, EightBitRoundTripsExactly) {
  const Image image = AllLevels(20, 30, 255);
  const std::string path = Path("image.png");
  std::string error;
  ASSERT_TRUE(WritePngImage(path, image, 8, &error)) << error;
  const PngHeader header = ReadHeader(ReadText(path));
  EXPECT_EQ(header.bit_depth, 8);
  EXPECT_EQ(header.colour_type, 0);
  Image read;
  ASSERT_TRUE(ReadPngImage(path, 0, 0, &read, &error)) << error;
  EXPECT_EQ(read.values(), image.values());
}

TEST_F(PngImageTest, ReadsValuesDividedByTypeMaximum) {
  Image a, b;
  std::string error;
  ASSERT_TRUE(ReadPngImage(WriteText("a.png", Bytes(kGrey8)), 1, 3, &a, &error))
      << error;
  ASSERT_TRUE(
      ReadPngImage(WriteText("b.png", Bytes(kGrey16)), 1, 2, &b, &error))
      << error;
  EXPECT_EQ(a(0, 0), 0.0f);
  EXPECT_EQ(a(0, 1), static_cast<float>(51.0 / 255.0));
  EXPECT_EQ(a(0, 2), 1.0f);
  EXPECT_EQ(b(0, 0), static_cast<float>(13107.0 / 65535.0));
  EXPECT_EQ(b(0, 1), 1.0f);
}

TEST_F(PngImageTest, ClampsAndZeroesNonFiniteOnWrite) {
  Image image(1, 4);
  image(0, 0) = -0.5f;
  image(0, 1) = 2.0f;
  image(0, 2) = std::numeric_limits<float>::quiet_NaN();
  image(0, 3) = std::numeric_limits<float>::infinity();
  const std::string path = Path("image.png");
  std::string error;
  ASSERT_TRUE(WritePngImage(path, image, 16, &error)) << error;
  Image read;
  ASSERT_TRUE(ReadPngImage(path, 1, 4, &read, &error)) << error;
  EXPECT_EQ(read.values(), (std::vector<float>{0.0f, 1.0f, 0.0f, 0.0f}));
}

TEST_F(PngImageTest, WriteRejectsBadBitsAndEmptyImage) {
  std::string error;
  EXPECT_FALSE(WritePngImage(Path("a.png"), Image(2, 2), 12, &error));
  EXPECT_TRUE(Contains(error, "bits = 12"));
  EXPECT_FALSE(WritePngImage(Path("b.png"), Image(), 16, &error));
  EXPECT_TRUE(Contains(error, "empty image"));
  EXPECT_TRUE(Entries(dir_).empty());
}

TEST_F(PngImageTest, MaskRoundTrips) {
  const Mask mask(2, 3, {0, 1, 1, 0, 0, 1});
  const std::string path = Path("mask.png");
  std::string error;
  ASSERT_TRUE(WritePngMask(path, mask, &error)) << error;
  Mask read;
  ASSERT_TRUE(ReadPngMask(path, 2, 3, &read, &error)) << error;
  EXPECT_EQ(read, mask);
  EXPECT_EQ(read.rows(), 2);
  EXPECT_EQ(read.cols(), 3);
}

TEST_F(PngImageTest, MaskNonZeroIsSignal) {
  Mask read;
  std::string error;
  ASSERT_TRUE(
      ReadPngMask(WriteText("m.png", Bytes(kMask16)), 1, 3, &read, &error))
      << error;
  EXPECT_EQ(read, Mask(1, 3, {0, 1, 1}));
}

// A Mask carries its shape, so values and size can no longer disagree (the
// old "2 values for a 2 x 3 image" case); an empty mask is still refused.
TEST_F(PngImageTest, MaskWriteChecksSize) {
  std::string error;
  EXPECT_FALSE(WritePngMask(Path("m.png"), Mask(0, 3), &error));
  EXPECT_TRUE(Contains(error, "m.png"));
  EXPECT_TRUE(Contains(error, "empty image"));
}

TEST_F(PngImageTest, RgbPictureIsAnRgbPng) {
  const std::vector<uint8_t> bgr = {255, 0, 0, 0, 0, 255};  // blue, red
  const std::string path = Path("picture.png");
  std::string error;
  ASSERT_TRUE(WritePngRgb(path, 1, 2, bgr, &error)) << error;
  const PngHeader header = ReadHeader(ReadText(path));
  EXPECT_EQ(header.width, 2);
  EXPECT_EQ(header.height, 1);
  EXPECT_EQ(header.bit_depth, 8);
  EXPECT_EQ(header.colour_type, 2);
  EXPECT_FALSE(WritePngRgb(path, 2, 2, bgr, &error));
  EXPECT_TRUE(Contains(error, "6 values"));
}

TEST_F(PngImageTest, MissingFile) {
  EXPECT_TRUE(Contains(ReadImageError(Path("none.png")), "cannot open"));
}

TEST_F(PngImageTest, NotAPng) {
  EXPECT_TRUE(Contains(ReadImageError(WriteText("text.png", "hello, world")),
                       "not a PNG file"));
}

TEST_F(PngImageTest, CorruptPng) {
  Image image(16, 16, 0.5f);
  const std::string path = Path("good.png");
  std::string error;
  ASSERT_TRUE(WritePngImage(path, image, 16, &error)) << error;
  // Keep the signature and the start of IHDR, drop the rest.
  const std::string truncated = ReadText(path).substr(0, 20);
  EXPECT_TRUE(
      Contains(ReadImageError(WriteText("bad.png", truncated)), "corrupt PNG"));
}

TEST_F(PngImageTest, ColourPng) {
  std::string error = ReadImageError(WriteColour("colour.png"));
  EXPECT_TRUE(Contains(error, "colour PNG with 3 channels"));
  Mask mask;
  EXPECT_FALSE(ReadPngMask(Path("colour.png"), 0, 0, &mask, &error));
  EXPECT_TRUE(Contains(error, "colour PNG"));
}

TEST_F(PngImageTest, SizeDiffersFromExpected) {
  const std::string path = Path("image.png");
  std::string error;
  ASSERT_TRUE(WritePngImage(path, Image(4, 5), 8, &error)) << error;
  EXPECT_TRUE(Contains(ReadImageError(path, 5, 4),
                       "image is 4 x 5 (rows x cols), expected 5 x 4"));
  Mask mask;
  EXPECT_FALSE(ReadPngMask(path, 4, 6, &mask, &error));
  EXPECT_TRUE(Contains(error, "expected 4 x 6"));
}

// Issue 21, case 17: a truncated PNG printed libpng's "PNG input buffer is
// incomplete" (no file name) before our line. Now stderr stays silent and
// the one error line names the file and the reason.
TEST_F(PngImageTest, ATruncatedPngIsOneLineNamingTheFile) {
  Image image(16, 16, 0.5f);
  image(3, 4) = 0.25f;
  const std::string path = Path("good.png");
  std::string error;
  ASSERT_TRUE(WritePngImage(path, image, 16, &error)) << error;
  const std::string bytes = ReadText(path);
  for (size_t keep :
       {size_t{20}, size_t{40}, bytes.size() - 20, bytes.size() - 1}) {
    const std::string cut = WriteText("cut.png", bytes.substr(0, keep));
    ::testing::internal::CaptureStderr();
    const std::string message = ReadImageError(cut);
    const std::string printed = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(printed, "") << keep;
    EXPECT_TRUE(Contains(message, "cut.png: corrupt PNG (")) << message;
    EXPECT_TRUE(IsOneLine(message)) << message;
  }
  // An intact file still decodes to the same levels.
  Image back;
  ASSERT_TRUE(ReadPngImage(path, 16, 16, &back, &error)) << error;
  EXPECT_NEAR(back(3, 4), 0.25f, 1e-4);  // 16-bit levels
  EXPECT_NEAR(back(0, 0), 0.5f, 1e-4);
}

}  // namespace
}  // namespace fls3d
