// .aris recordings (aris/aris_file.h): file header, every frame header, and
// the samples of the first and last frame.
#include "aris/aris_file.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  ArisFile file;
  std::string error;
  if (!OpenArisFile(WriteFuzzFile("recording.aris", data, size), &file,
                    &error)) {
    CheckOneLine(error);
    return 0;
  }
  for (int64_t k = 0; k < file.num_frames && k < 64; ++k) {
    ArisFrameHeader header;
    if (!ReadArisFrameHeader(file, k, &header, &error)) CheckOneLine(error);
  }
  for (int64_t k : {int64_t{0}, file.num_frames - 1}) {
    Image image;
    if (!ReadArisFrameImage(file, k, &image, &error)) CheckOneLine(error);
  }
  return 0;
}
