// frames.csv (io/frames_csv.h): accepted poses are finite, unit quaternions.
#include <cmath>

#include "fuzz/fuzz_file.h"
#include "io/frames_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  std::vector<FramePose> frames;
  std::string error;
  if (!ReadFramesCsv(WriteFuzzFile("frames.csv", data, size), &frames,
                     &error)) {
    CheckOneLine(error);
    return 0;
  }
  for (const FramePose& f : frames) {
    if (!CheckFrameName(f.name, &error)) std::abort();
    if (!f.world_from_sonar.translation.allFinite() ||
        std::abs(f.world_from_sonar.rotation.norm() - 1.0) > 1e-9) {
      std::abort();
    }
  }
  return 0;
}
