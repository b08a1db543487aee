// PNG encoding with libpng, into memory: the one encoder behind every PNG
// fls3d writes (images, masks, pictures). It replaced OpenCV's imgcodecs,
// whose GDAL-backed plug-ins made every fls3d process load ~150 shared
// libraries (about 0.17 s of CPU at each start, docs/speed.md).
#ifndef FLS3D_IO_PNG_ENCODER_H_
#define FLS3D_IO_PNG_ENCODER_H_

#include <cstdint>
#include <string>

namespace fls3d {

// Row-major interleaved pixels of one image. 16-bit samples are in the
// machine's byte order; `bgr` says 3-channel data is stored blue first
// (OpenCV's order, as the pictures hold it).
struct PngPixels {
  int rows = 0;
  int cols = 0;
  int channels = 1;            // 1 (grey) or 3 (colour)
  int bits = 8;                // 8 or 16 per sample
  bool bgr = false;            // 3 channels stored B, G, R
  const void* data = nullptr;  // rows * cols * channels samples
};

// Encodes `pixels` as a PNG file's bytes into `png`. False, with libpng's
// message in `why`, if the shape is unsupported or libpng fails.
bool EncodePng(const PngPixels& pixels, std::string* png, std::string* why);

}  // namespace fls3d

#endif  // FLS3D_IO_PNG_ENCODER_H_
