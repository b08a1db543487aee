// fls3d simulate: render a dataset recipe (datasets/recipes/*.json) into a
// sequence folder (FORMAT.md plus the extensions in datasets/README.md).
#include <gflags/gflags.h>

#include <iomanip>
#include <iostream>

#include "apps/command.h"
#include "apps/flag_options.h"
#include "apps/flags.h"
#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "io/atomic_file.h"

namespace fls3d {
namespace {
constexpr char kName[] = "simulate";
}  // namespace

int RunSimulate(int /*argc*/, char** /*argv*/) {
  GenerateOptions options;
  std::string error;
  if (!GenerateOptionsFromFlags(&options, &error)) {
    return ReportError(kName, error);
  }
  Recipe recipe;
  std::vector<std::string> splits;
  if (!ReadRecipe(FLAGS_recipe, &recipe, &error) ||
      !ApplyRecipeFlags(&recipe, &splits, &error)) {
    return ReportError(kName, error);
  }
  for (const std::string& split : splits) {
    options.split = split;
    const std::string folder =
        FLAGS_split == "all" ? JoinPath(FLAGS_output, split) : FLAGS_output;
    GenerateSummary summary;
    if (!GenerateSequence(recipe, options, folder, &summary, &error)) {
      return ReportError(kName, error);
    }
    std::cout << "fls3d simulate: " << recipe.name << "/" << split << ": "
              << summary.triplets << " triplets (" << summary.frames
              << " frames) -> " << folder << " in " << std::fixed
              << std::setprecision(1) << summary.seconds << " s; signal "
              << std::setprecision(1) << 100.0 * summary.signal_fraction
              << "% of pixels, non-bijective " << std::setprecision(2)
              << 100.0 * summary.non_bijective_fraction << "% of signal pixels"
              << std::endl;
  }
  return 0;
}

}  // namespace fls3d
