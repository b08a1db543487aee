// TUM trajectories (aris/tum_poses.h), then the nearest-pose lookup.
#include "aris/tum_poses.h"
#include "fuzz/fuzz_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  std::vector<TimedPose> poses;
  std::string error;
  if (!ReadTumPoses(WriteFuzzFile("poses.tum", data, size), &poses, &error)) {
    CheckOneLine(error);
    return 0;
  }
  NearestPose(poses, 0.0, 1.0);
  return 0;
}
