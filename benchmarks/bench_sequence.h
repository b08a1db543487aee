// Test data of the Google Benchmark programs: one noise-free w_x triplet of
// the w_x recipe per image size, rendered once per process (not timed) into a
// temporary folder, and loaded as the solver's problem data.
#ifndef FLS3D_BENCHMARKS_BENCH_SEQUENCE_H_
#define FLS3D_BENCHMARKS_BENCH_SEQUENCE_H_

#include <glog/logging.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"

namespace fls3d {

// The folder of a noise-free one-triplet w_x sequence with rows x cols pixels.
inline const std::string& SimulatedWxSequence(int rows, int cols) {
  static std::map<std::pair<int, int>, std::string> folders;
  auto it = folders.find({rows, cols});
  if (it != folders.end()) return it->second;
  Recipe recipe;
  std::string error;
  CHECK(ReadRecipe(std::string(FLS3D_SOURCE_DIR) + "/datasets/recipes/wx.json",
                   &recipe, &error))
      << error;
  recipe.sonar.num_range_bins = rows;
  recipe.sonar.num_beams = cols;
  recipe.noise.speckle_looks = 0.0;
  recipe.noise.gaussian_sigma = 0.0;
  GenerateOptions options;
  options.triplets = 1;
  const std::string folder =
      (std::filesystem::temp_directory_path() /
       ("fls3d_bench_" + std::to_string(rows) + "x" + std::to_string(cols) +
        "_" + std::to_string(::getpid())))
          .string();
  std::filesystem::remove_all(folder);
  GenerateSummary summary;
  CHECK(GenerateSequence(recipe, options, folder, &summary, &error)) << error;
  return folders[{rows, cols}] = folder;
}

// The first triplet of a sequence folder, loaded (the sonar model outlives
// the problem data that points at it).
struct LoadedTriplet {
  Sequence sequence;
  std::unique_ptr<SonarModel> sonar;
  TripletData data;
};

inline std::unique_ptr<LoadedTriplet> LoadFirstTriplet(
    const std::string& folder) {
  auto loaded = std::make_unique<LoadedTriplet>();
  std::string error;
  CHECK(LoadSequence(folder, &loaded->sequence, &error)) << error;
  loaded->sonar = std::make_unique<SonarModel>(loaded->sequence.sonar);
  CHECK(LoadTripletData(loaded->sequence, loaded->sequence.triplets[0],
                        *loaded->sonar, &loaded->data, &error))
      << error;
  return loaded;
}

}  // namespace fls3d

#endif  // FLS3D_BENCHMARKS_BENCH_SEQUENCE_H_
