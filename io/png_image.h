// Single-channel 8- and 16-bit PNG images and masks (FORMAT.md): decoded
// with libpng directly (its own stderr messages silenced, every error one
// line naming the file; at most 2^25 pixels), encoded with libpng too
// (io/png_encoder.h). Intensity = pixel value / type maximum, in [0, 1].
#ifndef FLS3D_IO_PNG_IMAGE_H_
#define FLS3D_IO_PNG_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "solver/image.h"
#include "solver/mask.h"

namespace fls3d {

// Reads an 8- or 16-bit single-channel PNG. When expected_rows/cols are > 0,
// a different size is an error naming the file and both sizes. Unreadable
// files, colour images and other depths are errors naming the file.
bool ReadPngImage(const std::string& path, int expected_rows, int expected_cols,
                  Image* image, std::string* error);
// The same for the bytes of a PNG file; `path` is for messages.
bool ParsePngImage(const std::string& bytes, const std::string& path,
                   int expected_rows, int expected_cols, Image* image,
                   std::string* error);
// Writes intensities clamped to [0, 1] as a 16-bit PNG (or 8-bit when
// bits == 8), atomically. Non-finite values are written as 0.
bool WritePngImage(const std::string& path, const Image& image, int bits,
                   std::string* error);

// Masks: non-zero = signal; read as 0/1, written as 0/255.
bool ReadPngMask(const std::string& path, int expected_rows, int expected_cols,
                 Mask* mask, std::string* error);
bool WritePngMask(const std::string& path, const Mask& mask,
                  std::string* error);

// Writes an 8-bit 3-channel (BGR, OpenCV order) picture for people, given as
// interleaved bytes, rows × cols × 3, atomically.
bool WritePngRgb(const std::string& path, int rows, int cols,
                 const std::vector<uint8_t>& bgr, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_PNG_IMAGE_H_
