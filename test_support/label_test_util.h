// Test-only: a small sequence for labelling tests, built from the shipped
// sample (two 128x32 triplets, one w_x and one t_x) by copying its frames
// under `copies` prefixes: 2 * copies triplets named c<k>_000000 and
// c<k>_000001, k = 0 .. copies - 1, in that triplet order.
#ifndef FLS3D_TEST_SUPPORT_LABEL_TEST_UTIL_H_
#define FLS3D_TEST_SUPPORT_LABEL_TEST_UTIL_H_

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fls3d {

inline std::string MakeSampleCopies(const std::string& folder, int copies) {
  namespace fs = std::filesystem;
  const fs::path sample = fs::path(FLS3D_SOURCE_DIR) / "datasets" / "sample";
  const fs::path seq = fs::path(folder);
  fs::create_directories(seq / "images");
  fs::create_directories(seq / "masks");
  fs::create_directories(seq / "elevation");
  fs::copy_file(sample / "sonar.json", seq / "sonar.json",
                fs::copy_options::overwrite_existing);
  std::ifstream frames_in(sample / "frames.csv");
  std::string header, line;
  std::getline(frames_in, header);
  std::vector<std::string> rows;
  while (std::getline(frames_in, line)) {
    if (!line.empty()) rows.push_back(line);
  }
  std::ofstream frames(seq / "frames.csv"), triplets(seq / "triplets.csv");
  frames << header << "\n";
  triplets << "target,prev,next\n";
  for (int k = 0; k < copies; ++k) {
    const std::string prefix = "c" + std::to_string(k) + "_";
    for (const std::string& row : rows) {
      const std::string name = row.substr(0, row.find(','));
      frames << prefix << row << "\n";
      for (const char* sub : {"images", "masks"}) {
        fs::copy_file(sample / sub / (name + ".png"),
                      seq / sub / (prefix + name + ".png"),
                      fs::copy_options::overwrite_existing);
      }
      if (fs::exists(sample / "elevation" / (name + ".npy"))) {
        fs::copy_file(sample / "elevation" / (name + ".npy"),
                      seq / "elevation" / (prefix + name + ".npy"),
                      fs::copy_options::overwrite_existing);
      }
    }
    for (const char* target : {"000000", "000001"}) {
      triplets << prefix << target << "," << prefix << target << "_prev,"
               << prefix << target << "_next\n";
    }
  }
  return folder;
}

}  // namespace fls3d

#endif  // FLS3D_TEST_SUPPORT_LABEL_TEST_UTIL_H_
