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
    // Navigation σ: absent (0) or within the documented bounds.
    const double rot_deg = f.rot_sigma_rad * 180.0 / 3.14159265358979323846;
    if ((f.rot_sigma_rad == 0.0) != (f.trans_sigma_m == 0.0) || rot_deg < 0.0 ||
        rot_deg > kMaxRotSigmaDeg + 1e-9 || f.trans_sigma_m < 0.0 ||
        f.trans_sigma_m > kMaxTransSigmaM) {
      std::abort();
    }
  }
  return 0;
}
