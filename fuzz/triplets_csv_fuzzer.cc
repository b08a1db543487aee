// triplets.csv (io/triplets_csv.h) against a fixed frames.csv of six frames.
#include "fuzz/fuzz_file.h"
#include "io/frames_csv.h"
#include "io/triplets_csv.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  static const std::vector<FramePose> frames = [] {
    std::vector<FramePose> f;
    for (const char* name :
         {"a", "b", "c", "000000_prev", "000000", "000000_next"}) {
      FramePose pose;
      pose.name = name;
      f.push_back(pose);
    }
    return f;
  }();
  std::vector<Triplet> triplets;
  std::string error;
  if (!ReadTripletsCsv(WriteFuzzFile("triplets.csv", data, size), frames,
                       &triplets, &error)) {
    CheckOneLine(error);
  }
  return 0;
}
