#include "io/png_encoder.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace fls3d {
namespace {

// Decodes with libpng's simplified API, a reader independent of ours, into
// the given format (PNG_FORMAT_RGB, PNG_FORMAT_LINEAR_Y, ...).
std::vector<uint8_t> Decode(const std::string& png, uint32_t format,
                            png_image* image) {
  *image = png_image{};
  image->version = PNG_IMAGE_VERSION;
  EXPECT_TRUE(png_image_begin_read_from_memory(image, png.data(), png.size()))
      << image->message;
  image->format = format;
  std::vector<uint8_t> pixels(PNG_IMAGE_SIZE(*image));
  EXPECT_TRUE(png_image_finish_read(image, nullptr, pixels.data(), 0, nullptr))
      << image->message;
  return pixels;
}

TEST(PngEncoderTest, ColourPicturesAreStoredRedGreenBlue) {
  // Two pixels, given blue first as the pictures hold them.
  const std::vector<uint8_t> bgr = {10, 20, 30, 200, 150, 100};
  PngPixels pixels;
  pixels.rows = 1;
  pixels.cols = 2;
  pixels.channels = 3;
  pixels.bgr = true;
  pixels.data = bgr.data();
  std::string png, why;
  ASSERT_TRUE(EncodePng(pixels, &png, &why)) << why;
  png_image image;
  const std::vector<uint8_t> rgb = Decode(png, PNG_FORMAT_RGB, &image);
  EXPECT_EQ(image.width, 2u);
  EXPECT_EQ(image.height, 1u);
  EXPECT_EQ(rgb, (std::vector<uint8_t>{30, 20, 10, 100, 150, 200}));
}

TEST(PngEncoderTest, SixteenBitSamplesKeepTheirValue) {
  const std::vector<uint16_t> levels = {0, 1, 258, 65535, 40000, 7};
  PngPixels pixels;
  pixels.rows = 2;
  pixels.cols = 3;
  pixels.bits = 16;
  pixels.data = levels.data();
  std::string png, why;
  ASSERT_TRUE(EncodePng(pixels, &png, &why)) << why;
  png_image image;
  const std::vector<uint8_t> bytes = Decode(png, PNG_FORMAT_LINEAR_Y, &image);
  ASSERT_EQ(bytes.size(), levels.size() * 2);
  // The simplified reader gives 16-bit samples in the machine's order.
  std::vector<uint16_t> decoded(levels.size());
  std::memcpy(decoded.data(), bytes.data(), bytes.size());
  EXPECT_EQ(decoded, levels);
}

TEST(PngEncoderTest, RefusesShapesPngCannotHold) {
  const uint8_t byte = 0;
  PngPixels pixels;
  pixels.rows = 1;
  pixels.cols = 1;
  pixels.data = &byte;
  std::string png, why;
  pixels.channels = 2;
  EXPECT_FALSE(EncodePng(pixels, &png, &why));
  pixels.channels = 1;
  pixels.bits = 12;
  EXPECT_FALSE(EncodePng(pixels, &png, &why));
  pixels.bits = 8;
  pixels.rows = 0;
  EXPECT_FALSE(EncodePng(pixels, &png, &why));
  EXPECT_EQ(why, "unsupported PNG shape");
  EXPECT_TRUE(png.empty());
}

}  // namespace
}  // namespace fls3d
