#include "io/png_encoder.h"

#include <png.h>
#include <zlib.h>

#include <vector>

#include "io/png_messages.h"

namespace fls3d {
namespace {

// Where libpng's output goes, and its error message (png_messages.h).
struct PngSink {
  std::string* bytes = nullptr;
  PngMessage message;
};

void SinkWrite(png_structp png, png_bytep data, size_t n) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  sink->bytes->append(reinterpret_cast<const char*>(data), n);
}

void SinkFlush(png_structp) {}

// The libpng calls between one setjmp and the end of the image: only plain
// locals here, since a longjmp out of libpng skips destructors. `rows`
// points at each row's first byte.
bool WriteRows(png_structp png, png_infop info, const PngPixels& pixels,
               png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_IHDR(png, info, pixels.cols, pixels.rows, pixels.bits,
               pixels.channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // OpenCV's encoder settings, which fls3d used before: the fastest zlib
  // level with run-length matching, and the one "sub" filter instead of
  // libpng's trial of all five per row (which took 1.6x the time). The
  // files are written once per run and read rarely.
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_mem_level(png, MAX_MEM_LEVEL);
  png_set_compression_strategy(png, Z_RLE);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_write_info(png, info);
  if (pixels.bgr) png_set_bgr(png);
  const uint16_t probe = 1;
  const bool little_endian = *reinterpret_cast<const uint8_t*>(&probe) == 1;
  if (pixels.bits == 16 && little_endian) png_set_swap(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

bool EncodePng(const PngPixels& pixels, std::string* png, std::string* why) {
  if (pixels.rows <= 0 || pixels.cols <= 0 || pixels.data == nullptr ||
      (pixels.channels != 1 && pixels.channels != 3) ||
      (pixels.bits != 8 && pixels.bits != 16) ||
      (pixels.bgr && pixels.channels != 3)) {
    *why = "unsupported PNG shape";
    return false;
  }
  const size_t row_bytes =
      static_cast<size_t>(pixels.cols) * pixels.channels * (pixels.bits / 8);
  std::vector<png_bytep> rows(pixels.rows);
  // libpng takes non-const row pointers; with the transforms above it only
  // reads them.
  auto* first = static_cast<png_bytep>(const_cast<void*>(pixels.data));
  for (int r = 0; r < pixels.rows; ++r) rows[r] = first + r * row_bytes;

  std::string bytes;
  PngSink sink;
  sink.bytes = &bytes;
  png_structp writer = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, &sink.message, KeepPngError, DropPngWarning);
  png_infop info = writer != nullptr ? png_create_info_struct(writer) : nullptr;
  bool ok = info != nullptr;
  if (ok) {
    png_set_write_fn(writer, &sink, SinkWrite, SinkFlush);
    ok = WriteRows(writer, info, pixels, rows.data());
  }
  png_destroy_write_struct(&writer, &info);
  if (!ok) {
    *why = sink.message.text[0] != '\0' ? sink.message.text
                                        : "libpng out of memory";
    return false;
  }
  *png = std::move(bytes);
  return true;
}

}  // namespace fls3d
