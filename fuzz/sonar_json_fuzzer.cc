// sonar.json (io/sonar_json.h): accepted geometries must build a SonarModel.
#include "fuzz/fuzz_file.h"
#include "io/sonar_json.h"
#include "solver/sonar_model.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fls3d;
  SonarGeometry geometry;
  std::string error;
  if (!ReadSonarJson(WriteFuzzFile("sonar.json", data, size), &geometry,
                     &error)) {
    CheckOneLine(error);
    return 0;
  }
  const SonarModel sonar(geometry);  // CHECK-fails on an invalid geometry
  if (sonar.rows() < 2 || sonar.cols() < 2) std::abort();
  return 0;
}
