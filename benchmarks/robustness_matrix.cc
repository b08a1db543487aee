// The photometric robustness matrix (issue 14): for ω_x and t_z, a few test
// triplets per case at 512x128, every simulated brightness effect alone and
// combined, and the median MAE of two solver settings side by side in one
// run: the default ElevationSolverOptions and the previous default (no
// photometric model, the L1 sweep), with their median solve times.
//
//   build/benchmarks/robustness_matrix              # 5 triplets per case
//   build/benchmarks/robustness_matrix --triplets 2 --cases clean,all
//
// Cases (recipe overrides of datasets/recipes/{wx,tz}.json; t_z's
// heave-dependent brightness is the renderer's physics in every case):
//   clean    noise-free, no receiver effect
//   beam     vertical beam pattern, σ = 3.5° (a quarter of the aperture)
//   gain     10% per-frame gain jitter (gain_jitter 0.1)
//   tvg      per-frame TVG curve drift (tvg_jitter 0.3)
//   speckle  the recipes' speckle (16 looks) and Gaussian noise (0.005)
//   bgs      beam + gain + speckle (the combined target case)
//   all      beam + gain + tvg + speckle
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "eval/elevation_error.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"
#include "util/statistics.h"

DEFINE_int32(triplets, 5, "Test triplets per case.");
DEFINE_string(motions, "wx,tz", "Comma-separated recipe names.");
DEFINE_string(cases, "clean,beam,gain,tvg,speckle,bgs,all",
              "Comma-separated cases (see the file comment).");
DEFINE_bool(previous, true,
            "Also solve with the previous default (no photometric model).");
DEFINE_int32(threads, 2, "Threads for simulator and solver.");
DEFINE_string(recipes, FLS3D_SOURCE_DIR "/datasets/recipes",
              "Folder of the motion recipes.");

namespace fls3d {
namespace {

double Now() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream s(list);
  for (std::string item; std::getline(s, item, ',');) out.push_back(item);
  return out;
}

// Applies case `name` to `recipe`; false for an unknown name.
bool ApplyCase(const std::string& name, Recipe* recipe) {
  const bool beam = name == "beam" || name == "bgs" || name == "all";
  const bool gain = name == "gain" || name == "bgs" || name == "all";
  const bool tvg = name == "tvg" || name == "all";
  const bool speckle = name == "speckle" || name == "bgs" || name == "all";
  if (!beam && !gain && !tvg && !speckle && name != "clean") return false;
  recipe->renderer.vertical_beam_sigma_deg =
      beam ? 0.25 * recipe->sonar.elevation_aperture_deg : 0.0;
  recipe->noise.gain_jitter = gain ? 0.1 : 0.0;
  recipe->noise.tvg_jitter = tvg ? 0.3 : 0.0;
  if (!speckle) {
    recipe->noise.speckle_looks = 0.0;
    recipe->noise.gaussian_sigma = 0.0;
  }
  return true;
}

// main's default before the photometric model (issue 14).
ElevationSolverOptions PreviousDefault(int num_threads) {
  ElevationSolverOptions options = PreviousSolverDefaults();
  options.num_threads = num_threads;
  return options;
}

struct CaseResult {
  std::vector<double> mae_rad[2], seconds[2];
  // The default's self-check (solver/photometric_fit.h).
  std::vector<double> scale_ratio, flat_share;
  int poor = 0;
};

double MedianOf(std::vector<double> v) { return Median(&v); }

bool RunCase(const std::string& motion, const std::string& name,
             const std::string& folder, CaseResult* result,
             std::string* error) {
  Recipe recipe;
  if (!ReadRecipe(FLAGS_recipes + "/" + motion + ".json", &recipe, error)) {
    return false;
  }
  recipe.sonar.num_range_bins = 512;
  recipe.sonar.num_beams = 128;
  if (!ApplyCase(name, &recipe)) {
    *error = "--cases: unknown case '" + name + "'";
    return false;
  }
  GenerateOptions generate;
  generate.triplets = FLAGS_triplets;
  generate.num_threads = FLAGS_threads;
  GenerateSummary generated;
  if (!GenerateSequence(recipe, generate, folder, &generated, error)) {
    return false;
  }
  Sequence sequence;
  if (!LoadSequence(folder, &sequence, error)) return false;
  const SonarModel sonar(sequence.sonar);
  ElevationSolverOptions settings[2] = {ElevationSolverOptions(),
                                        PreviousDefault(FLAGS_threads)};
  settings[0].num_threads = FLAGS_threads;
  for (const Triplet& triplet : sequence.triplets) {
    TripletData data;
    if (!LoadTripletData(sequence, triplet, sonar, &data, error)) return false;
    for (int k = 0; k < (FLAGS_previous ? 2 : 1); ++k) {
      ElevationSolution solution;
      SolveSummary summary;
      const double t0 = Now();
      if (!SolveElevation(settings[k], data.problem, &solution, &summary,
                          error)) {
        return false;
      }
      result->seconds[k].push_back(Now() - t0);
      result->mae_rad[k].push_back(
          CompareElevation(solution.elevation_rad, data.truth_elevation_rad)
              .mae_rad);
      if (k == 0) {
        result->scale_ratio.push_back(summary.fit.scale_ratio);
        result->flat_share.push_back(summary.fit.flat_share);
        result->poor += summary.fit.poor;
      }
    }
  }
  return true;
}

std::string Fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, v);
  return buffer;
}

int Run() {
  if (FLAGS_triplets < 1 || FLAGS_threads < 1) {
    std::cerr << "robustness_matrix: error: --triplets and --threads must be "
                 ">= 1"
              << std::endl;
    return 2;
  }
  const double start = Now();
  const std::string root = (std::filesystem::temp_directory_path() /
                            ("fls3d_robustness_" + std::to_string(::getpid())))
                               .string();
  std::ostringstream md;
  md << "| motion | case | default MAE [rad] | previous MAE [rad] | default "
        "solve [s] | previous solve [s] | fit scale ratio | flat share | poor "
        "fits |\n|---|---|---|---|---|---|---|---|---|\n";
  std::string error;
  for (const std::string& motion : SplitList(FLAGS_motions)) {
    for (const std::string& name : SplitList(FLAGS_cases)) {
      std::cerr << "robustness_matrix: " << motion << " " << name << " ..."
                << std::endl;
      CaseResult r;
      if (!RunCase(motion, name, root + "/" + motion + "_" + name, &r,
                   &error)) {
        std::cerr << "robustness_matrix: error: " << error << std::endl;
        std::filesystem::remove_all(root);
        return 2;
      }
      auto cell = [&](const std::vector<double>& v, int digits) {
        return v.empty() ? std::string("-") : Fixed(MedianOf(v), digits);
      };
      md << "| " << motion << " | " << name << " | " << cell(r.mae_rad[0], 4)
         << " | " << cell(r.mae_rad[1], 4) << " | " << cell(r.seconds[0], 2)
         << " | " << cell(r.seconds[1], 2) << " | " << cell(r.scale_ratio, 2)
         << " | " << cell(r.flat_share, 3) << " | " << r.poor << "/"
         << r.scale_ratio.size() << " |\n";
      std::cerr << md.str().substr(md.str().rfind("| " + motion));
    }
  }
  md << "\nMedians over " << FLAGS_triplets
     << " test triplets per case, 512x128; wall time "
     << Fixed(Now() - start, 0) << " s, " << FLAGS_threads << " threads.\n";
  std::cout << md.str() << std::flush;
  std::filesystem::remove_all(root);
  return 0;
}

}  // namespace
}  // namespace fls3d

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "Photometric robustness matrix: default vs previous solver defaults.");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  return fls3d::Run();
}
