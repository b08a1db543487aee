// .npy elevation maps (io/npy_file.h), any shape and of a fixed one.
#include "fuzz/fuzz_file.h"
#include "io/npy_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  const std::string path = WriteFuzzFile("map.npy", data, size);
  Image map;
  std::string error;
  if (!ReadNpyFloat32(path, 0, 0, &map, &error)) CheckOneLine(error);
  if (!ReadNpyFloat32(path, 4, 3, &map, &error)) {
    CheckOneLine(error);
  } else if (map.rows() != 4 || map.cols() != 3) {
    std::abort();
  }
  return 0;
}
