// fls3d simulate: render a dataset recipe (datasets/recipes/*.json) into a
// sequence folder (FORMAT.md plus the extensions in datasets/README.md).
#include <gflags/gflags.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "io/atomic_file.h"

DEFINE_string(recipe, "", "Dataset recipe JSON (datasets/recipes/*.json).");
DEFINE_string(split, "test",
              "Split to render: train, val, test, or all (then --output/train, "
              "--output/val, --output/test).");
DEFINE_string(scale, "default",
              "Dataset size: default (the recipe's small sizes) or table1 "
              "(the paper's Table I: 3000 train, 1500 val, 1500 test).");
DEFINE_int64(seed, -1,
             "Overrides the recipe's seed (poses, motions, noise); -1 = keep. "
             "Terrains follow their terrain_seeds.");
DEFINE_int32(triplets, 0,
             "Overrides the number of triplets per split; 0 = keep.");
DEFINE_double(speckle_sigma, -1.0,
              "Overrides the recipe's speckle: relative standard deviation of "
              "the unit-mean gamma speckle (looks = 1/sigma^2; 0 = none); "
              "-1 = keep.");
DEFINE_double(gaussian_sigma, -1.0,
              "Overrides the recipe's additive Gaussian noise [intensity]; "
              "0 = none; -1 = keep.");
// --threads is a common flag (apps/common_flags.cc).

namespace fls3d {
namespace {

constexpr char kName[] = "simulate";

bool CheckFlags(std::string* error) {
  std::ostringstream s;
  if (FLAGS_recipe.empty()) {
    s << "--recipe is required (e.g. datasets/recipes/wx.json)";
  } else if (FLAGS_output.empty()) {
    s << "--output is required (the sequence folder to create)";
  } else if (FLAGS_split != "train" && FLAGS_split != "val" &&
             FLAGS_split != "test" && FLAGS_split != "all") {
    s << "--split = '" << FLAGS_split << "' must be train, val, test or all";
  } else if (FLAGS_scale != "default" && FLAGS_scale != "table1") {
    s << "--scale = '" << FLAGS_scale << "' must be default or table1";
  } else if (FLAGS_seed < -1) {
    s << "--seed = " << FLAGS_seed << " must be >= 0 (or -1 = the recipe's)";
  } else if (FLAGS_triplets < 0) {
    s << "--triplets = " << FLAGS_triplets << " must be >= 0";
  } else if (!(FLAGS_speckle_sigma >= 0.0 || FLAGS_speckle_sigma == -1.0) ||
             !std::isfinite(FLAGS_speckle_sigma)) {
    // NaN fails every comparison: it used to mean "keep" silently.
    s << "--speckle_sigma = " << FLAGS_speckle_sigma
      << " must be a finite number >= 0 (or -1 = the recipe's)";
  } else if (!(FLAGS_gaussian_sigma >= 0.0 || FLAGS_gaussian_sigma == -1.0) ||
             !std::isfinite(FLAGS_gaussian_sigma)) {
    s << "--gaussian_sigma = " << FLAGS_gaussian_sigma
      << " must be a finite number >= 0 (or -1 = the recipe's)";
  } else if (FLAGS_threads < 0) {
    s << "--threads = " << FLAGS_threads << " must be >= 0";
  } else {
    return true;
  }
  *error = s.str();
  return false;
}

}  // namespace

int RunSimulate(int /*argc*/, char** /*argv*/) {
  std::string error;
  if (!CheckFlags(&error)) return ReportError(kName, error);
  Recipe recipe;
  if (!ReadRecipe(FLAGS_recipe, &recipe, &error))
    return ReportError(kName, error);
  if (FLAGS_seed >= 0) recipe.seed = static_cast<uint64_t>(FLAGS_seed);
  if (FLAGS_speckle_sigma >= 0.0) {
    recipe.noise.speckle_looks =
        FLAGS_speckle_sigma > 0.0
            ? 1.0 / (FLAGS_speckle_sigma * FLAGS_speckle_sigma)
            : 0.0;
  }
  if (FLAGS_gaussian_sigma >= 0.0)
    recipe.noise.gaussian_sigma = FLAGS_gaussian_sigma;
  if (!recipe.noise.Check(&error)) {
    return ReportError(kName, "noise flags: " + error);
  }
  std::vector<std::string> splits;
  if (FLAGS_split == "all") {
    for (const SplitSpec& split : recipe.splits) splits.push_back(split.name);
  } else if (recipe.FindSplit(FLAGS_split) == nullptr) {
    return ReportError(kName, FLAGS_recipe + ": splits." + FLAGS_split +
                                  " is not defined in this recipe");
  } else {
    splits.push_back(FLAGS_split);
  }
  for (const std::string& split : splits) {
    GenerateOptions options;
    options.split = split;
    options.table1_size = FLAGS_scale == "table1";
    options.triplets = FLAGS_triplets;
    options.num_threads = FLAGS_threads;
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
