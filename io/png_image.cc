#include "io/png_image.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "io/atomic_file.h"

namespace fls3d {
namespace {

constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";
constexpr size_t kPngSignatureSize = 8;

std::string SizeText(int rows, int cols) {
  return std::to_string(rows) + " x " + std::to_string(cols) + " (rows x cols)";
}

// Reads and decodes a single-channel 8- or 16-bit PNG into `mat`, as stored
// (IMREAD_UNCHANGED, so that colour and depth can be reported, not
// converted).
bool DecodeGreyPng(const std::string& path, int expected_rows,
                   int expected_cols, cv::Mat* mat, std::string* error) {
  std::string bytes;
  if (!ReadFileToString(path, &bytes, error)) return false;
  if (bytes.size() < kPngSignatureSize ||
      bytes.compare(0, kPngSignatureSize, kPngSignature, kPngSignatureSize) !=
          0) {
    *error = path + ": not a PNG file (bad signature)";
    return false;
  }
  cv::Mat decoded;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                         bytes.data());
    decoded = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    decoded = cv::Mat();
  }
  if (decoded.empty()) {
    *error = path + ": corrupt PNG (cannot be decoded)";
    return false;
  }
  if (decoded.channels() != 1) {
    *error = path + ": colour PNG with " + std::to_string(decoded.channels()) +
             " channels, expected a single-channel grey image";
    return false;
  }
  if (decoded.depth() != CV_8U && decoded.depth() != CV_16U) {
    *error = path + ": unsupported PNG bit depth, expected 8 or 16 bits";
    return false;
  }
  if (expected_rows > 0 && expected_cols > 0 &&
      (decoded.rows != expected_rows || decoded.cols != expected_cols)) {
    *error = path + ": image is " + SizeText(decoded.rows, decoded.cols) +
             ", expected " + SizeText(expected_rows, expected_cols);
    return false;
  }
  *mat = decoded;
  return true;
}

bool EncodeAndWrite(const std::string& path, const cv::Mat& mat,
                    std::string* error) {
  std::vector<uchar> buffer;
  bool ok = false;
  try {
    ok = cv::imencode(".png", mat, buffer);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) {
    *error = path + ": PNG encoding failed";
    return false;
  }
  return WriteFileAtomically(path, std::string(buffer.begin(), buffer.end()),
                             error);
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
  cv::Mat mat;
  if (!DecodeGreyPng(path, expected_rows, expected_cols, &mat, error)) {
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
  cv::Mat mat(image.rows(), image.cols(), bits == 8 ? CV_8UC1 : CV_16UC1);
  for (int r = 0; r < image.rows(); ++r) {
    for (int c = 0; c < image.cols(); ++c) {
      const float v = image(r, c);
      const double clamped = std::isfinite(v) ? std::clamp<double>(v, 0, 1) : 0;
      const long level = std::lround(clamped * max_value);
      if (bits == 8) {
        mat.at<uint8_t>(r, c) = static_cast<uint8_t>(level);
      } else {
        mat.at<uint16_t>(r, c) = static_cast<uint16_t>(level);
      }
    }
  }
  return EncodeAndWrite(path, mat, error);
}

bool ReadPngMask(const std::string& path, int expected_rows, int expected_cols,
                 std::vector<uint8_t>* mask, std::string* error) {
  cv::Mat mat;
  if (!DecodeGreyPng(path, expected_rows, expected_cols, &mat, error)) {
    return false;
  }
  std::vector<uint8_t> result(static_cast<size_t>(mat.rows) * mat.cols);
  const bool eight_bit = mat.depth() == CV_8U;
  size_t i = 0;
  for (int r = 0; r < mat.rows; ++r) {
    for (int c = 0; c < mat.cols; ++c, ++i) {
      const bool signal =
          eight_bit ? mat.at<uint8_t>(r, c) != 0 : mat.at<uint16_t>(r, c) != 0;
      result[i] = signal ? 1 : 0;
    }
  }
  *mask = std::move(result);
  return true;
}

bool WritePngMask(const std::string& path, int rows, int cols,
                  const std::vector<uint8_t>& mask, std::string* error) {
  if (!CheckWriteSize(path, rows, cols, mask.size(), 1, error)) return false;
  // 255 rather than 1 so that the mask is visible in an image viewer.
  cv::Mat mat(rows, cols, CV_8UC1);
  size_t i = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c, ++i) {
      mat.at<uint8_t>(r, c) = mask[i] != 0 ? 255 : 0;
    }
  }
  return EncodeAndWrite(path, mat, error);
}

bool WritePngRgb(const std::string& path, int rows, int cols,
                 const std::vector<uint8_t>& bgr, std::string* error) {
  if (!CheckWriteSize(path, rows, cols, bgr.size(), 3, error)) return false;
  // imencode reads the Mat without modifying it; the const_cast only adapts
  // the constructor's signature.
  const cv::Mat mat(rows, cols, CV_8UC3, const_cast<uint8_t*>(bgr.data()));
  return EncodeAndWrite(path, mat, error);
}

}  // namespace fls3d
