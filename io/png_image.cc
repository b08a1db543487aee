#include "io/png_image.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core.hpp>

#include "io/atomic_file.h"
#include "io/png_encoder.h"
#include "io/png_messages.h"

namespace fls3d {
namespace {

constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";
constexpr size_t kPngSignatureSize = 8;
// The most pixels a PNG may decode to (64 MB at 16 bits), checked from its
// header before the pixels are allocated.
constexpr uint64_t kMaxDecodedPixels = uint64_t{1} << 25;

std::string SizeText(int rows, int cols) {
  return std::to_string(rows) + " x " + std::to_string(cols) + " (rows x cols)";
}

// The bytes being decoded, and libpng's error message (png_messages.h).
struct PngSource {
  const unsigned char* data = nullptr;
  size_t size = 0;
  size_t offset = 0;
  PngMessage message;
};

void PngRead(png_structp png, png_bytep out, size_t n) {
  auto* source = static_cast<PngSource*>(png_get_io_ptr(png));
  if (source->size - source->offset < n) {
    png_error(png, "the file ends early (truncated)");
  }
  std::memcpy(out, source->data + source->offset, n);
  source->offset += n;
}

struct PngHeader {
  png_uint_32 rows = 0, cols = 0;
  int bit_depth = 0, colour_type = 0, channels = 0;
};

// The two steps that can fail inside libpng, each with its own setjmp and
// only plain locals (a longjmp skips destructors): the header (with the
// transforms to 8 or 16 bits, native byte order), then the rows.
bool ReadPngHeader(png_structp png, png_infop info, PngHeader* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  header->rows = png_get_image_height(png, info);
  header->cols = png_get_image_width(png, info);
  header->colour_type = png_get_color_type(png, info);
  if (header->colour_type == PNG_COLOR_TYPE_GRAY &&
      png_get_bit_depth(png, info) < 8) {
    png_set_expand_gray_1_2_4_to_8(png);
  }
  if (png_get_bit_depth(png, info) == 16) png_set_swap(png);
  png_read_update_info(png, info);
  header->bit_depth = png_get_bit_depth(png, info);
  header->channels = png_get_channels(png, info);
  if (header->colour_type == PNG_COLOR_TYPE_PALETTE) header->channels = 3;
  return true;
}

bool ReadPngRows(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

// Decodes a single-channel 8- or 16-bit PNG (bytes read from `path`) into
// `mat`, as stored, so that colour and depth can be reported, not converted.
// The size is checked (expected, and at most kMaxDecodedPixels) before the
// pixels are allocated.
bool DecodeGreyPngBytes(const std::string& bytes, const std::string& path,
                        int expected_rows, int expected_cols, cv::Mat* mat,
                        std::string* error) {
  PngSource source;
  source.data = reinterpret_cast<const unsigned char*>(bytes.data());
  source.size = bytes.size();
  png_structp png = png_create_read_struct(
      PNG_LIBPNG_VER_STRING, &source.message, &KeepPngError, &DropPngWarning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    *error = path + ": cannot start the PNG decoder";
    return false;
  }
  png_set_read_fn(png, &source, &PngRead);
  PngHeader header;
  std::string problem;
  cv::Mat decoded;
  std::vector<png_bytep> row_pointers;
  if (!ReadPngHeader(png, info, &header)) {
    problem = "corrupt PNG (" + std::string(source.message.text) + ")";
  } else if (header.colour_type != PNG_COLOR_TYPE_GRAY) {
    problem = "colour PNG with " + std::to_string(header.channels) +
              " channels, expected a single-channel grey image";
  } else if (header.bit_depth != 8 && header.bit_depth != 16) {
    problem = "unsupported PNG bit depth, expected 8 or 16 bits";
  } else if (expected_rows > 0 && expected_cols > 0 &&
             (header.rows != static_cast<png_uint_32>(expected_rows) ||
              header.cols != static_cast<png_uint_32>(expected_cols))) {
    problem =
        "image is " +
        SizeText(static_cast<int>(header.rows), static_cast<int>(header.cols)) +
        ", expected " + SizeText(expected_rows, expected_cols);
  } else if (static_cast<uint64_t>(header.rows) * header.cols >
             kMaxDecodedPixels) {
    problem = "image is " + std::to_string(header.rows) + " x " +
              std::to_string(header.cols) + ", more than " +
              std::to_string(kMaxDecodedPixels) + " pixels";
  } else {
    decoded.create(static_cast<int>(header.rows), static_cast<int>(header.cols),
                   header.bit_depth == 8 ? CV_8UC1 : CV_16UC1);
    row_pointers.resize(header.rows);
    for (png_uint_32 r = 0; r < header.rows; ++r) {
      row_pointers[r] = decoded.ptr<png_byte>(static_cast<int>(r));
    }
    if (!ReadPngRows(png, row_pointers.data())) {
      problem = "corrupt PNG (" + std::string(source.message.text) + ")";
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (!problem.empty()) {
    *error = path + ": " + problem;
    return false;
  }
  *mat = decoded;
  return true;
}

bool CheckSignatureAndDecode(const std::string& bytes, const std::string& path,
                             int expected_rows, int expected_cols, cv::Mat* mat,
                             std::string* error) {
  if (bytes.size() < kPngSignatureSize ||
      bytes.compare(0, kPngSignatureSize, kPngSignature, kPngSignatureSize) !=
          0) {
    *error = path + ": not a PNG file (bad signature)";
    return false;
  }
  return DecodeGreyPngBytes(bytes, path, expected_rows, expected_cols, mat,
                            error);
}

bool DecodeGreyPng(const std::string& path, int expected_rows,
                   int expected_cols, cv::Mat* mat, std::string* error) {
  std::string bytes;
  return ReadFileToString(path, &bytes, error) &&
         CheckSignatureAndDecode(bytes, path, expected_rows, expected_cols, mat,
                                 error);
}

bool EncodeAndWrite(const std::string& path, const PngPixels& pixels,
                    std::string* error) {
  std::string png, why;
  if (!EncodePng(pixels, &png, &why)) {
    *error = path + ": PNG encoding failed (" + why + ")";
    return false;
  }
  return WriteFileAtomically(path, png, error);
}

PngPixels GreyPixels(int rows, int cols, int bits, const void* data) {
  PngPixels pixels;
  pixels.rows = rows;
  pixels.cols = cols;
  pixels.bits = bits;
  pixels.data = data;
  return pixels;
}

bool CheckWriteSize(const std::string& path, int rows, int cols, size_t size,
                    size_t channels, std::string* error) {
  if (rows <= 0 || cols <= 0) {
    *error =
        path + ": cannot write an empty image (" + SizeText(rows, cols) + ")";
    return false;
  }
  if (size != static_cast<size_t>(rows) * cols * channels) {
    *error = path + ": " + std::to_string(size) + " values for a " +
             SizeText(rows, cols) + " image with " + std::to_string(channels) +
             " channel(s)";
    return false;
  }
  return true;
}

}  // namespace

bool ReadPngImage(const std::string& path, int expected_rows, int expected_cols,
                  Image* image, std::string* error) {
  std::string bytes;
  return ReadFileToString(path, &bytes, error) &&
         ParsePngImage(bytes, path, expected_rows, expected_cols, image, error);
}

bool ParsePngImage(const std::string& bytes, const std::string& path,
                   int expected_rows, int expected_cols, Image* image,
                   std::string* error) {
  cv::Mat mat;
  if (!CheckSignatureAndDecode(bytes, path, expected_rows, expected_cols, &mat,
                               error)) {
    return false;
  }
  Image result(mat.rows, mat.cols);
  const bool eight_bit = mat.depth() == CV_8U;
  // Divided in double, then rounded once: the float nearest level / max, so
  // that WritePngImage(ReadPngImage(x)) and the reverse round trip exactly.
  const double max_level = eight_bit ? 255.0 : 65535.0;
  for (int r = 0; r < mat.rows; ++r) {
    for (int c = 0; c < mat.cols; ++c) {
      const double level =
          eight_bit ? mat.at<uint8_t>(r, c) : mat.at<uint16_t>(r, c);
      result(r, c) = static_cast<float>(level / max_level);
    }
  }
  *image = std::move(result);
  return true;
}

bool WritePngImage(const std::string& path, const Image& image, int bits,
                   std::string* error) {
  if (bits != 8 && bits != 16) {
    *error = path + ": bits = " + std::to_string(bits) + " must be 8 or 16";
    return false;
  }
  if (!CheckWriteSize(path, image.rows(), image.cols(), image.size(), 1,
                      error)) {
    return false;
  }
  const double max_value = bits == 8 ? 255.0 : 65535.0;
  std::vector<uint8_t> levels8(bits == 8 ? image.size() : 0);
  std::vector<uint16_t> levels16(bits == 16 ? image.size() : 0);
  for (size_t p = 0; p < image.size(); ++p) {
    const float v = image.data()[p];
    const double clamped = std::isfinite(v) ? std::clamp<double>(v, 0, 1) : 0;
    const long level = std::lround(clamped * max_value);
    if (bits == 8) {
      levels8[p] = static_cast<uint8_t>(level);
    } else {
      levels16[p] = static_cast<uint16_t>(level);
    }
  }
  const void* data = bits == 8 ? static_cast<const void*>(levels8.data())
                               : static_cast<const void*>(levels16.data());
  return EncodeAndWrite(
      path, GreyPixels(image.rows(), image.cols(), bits, data), error);
}

bool ReadPngMask(const std::string& path, int expected_rows, int expected_cols,
                 Mask* mask, std::string* error) {
  cv::Mat mat;
  if (!DecodeGreyPng(path, expected_rows, expected_cols, &mat, error)) {
    return false;
  }
  Mask result(mat.rows, mat.cols);
  const bool eight_bit = mat.depth() == CV_8U;
  for (int r = 0; r < mat.rows; ++r) {
    for (int c = 0; c < mat.cols; ++c) {
      const bool signal =
          eight_bit ? mat.at<uint8_t>(r, c) != 0 : mat.at<uint16_t>(r, c) != 0;
      result(r, c) = signal ? 1 : 0;
    }
  }
  *mask = std::move(result);
  return true;
}

bool WritePngMask(const std::string& path, const Mask& mask,
                  std::string* error) {
  if (!CheckWriteSize(path, mask.rows(), mask.cols(), mask.size(), 1, error)) {
    return false;
  }
  // 255 rather than 1 so that the mask is visible in an image viewer.
  std::vector<uint8_t> levels(mask.size());
  for (size_t p = 0; p < mask.size(); ++p) {
    levels[p] = mask.data()[p] != 0 ? 255 : 0;
  }
  return EncodeAndWrite(
      path, GreyPixels(mask.rows(), mask.cols(), 8, levels.data()), error);
}

bool WritePngRgb(const std::string& path, int rows, int cols,
                 const std::vector<uint8_t>& bgr, std::string* error) {
  if (!CheckWriteSize(path, rows, cols, bgr.size(), 3, error)) return false;
  PngPixels pixels = GreyPixels(rows, cols, 8, bgr.data());
  pixels.channels = 3;
  pixels.bgr = true;
  return EncodeAndWrite(path, pixels, error);
}

}  // namespace fls3d
