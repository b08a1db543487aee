// PNG images and masks through our decoder (io/png_image.h).
#include "fuzz/fuzz_file.h"
#include "io/png_image.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  const std::string path = WriteFuzzFile("image.png", data, size);
  Image image;
  std::string error;
  if (ReadPngImage(path, 0, 0, &image, &error)) {
    for (float v : image.values()) {
      if (!(v >= 0.0f && v <= 1.0f)) std::abort();
    }
  } else {
    CheckOneLine(error);
  }
  Mask mask;
  if (!ReadPngMask(path, 0, 0, &mask, &error)) CheckOneLine(error);
  return 0;
}
