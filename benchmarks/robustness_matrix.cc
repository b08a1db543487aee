// The photometric robustness matrix (issue 14): for ω_x and t_z, a few test
// triplets per case at 512x128, every simulated brightness effect alone and
// combined, and the median MAE of two solver settings side by side in one
// run (--settings): `default` (ElevationSolverOptions()), `previous` (the
// solver before issue 14: no photometric model, the L1 sweep), `l1` and
// `zncc` (the default with that sweep cost), `library` (the library's
// defaults, whatever the candidate flags give `default`), `beam` and `nobeam`
// (the default with the vertical beam-pattern term on or off,
// GainFieldOptions::beam_pattern), `two_rounds` (the default with a refit
// at the finer level, finer_level_rounds = 2), `no_instruments` (the beam
// fitted by least squares, beam_regressor_smoothing_px = 0: the default
// before 2026-12-24), with their median solve times.
//
//   build/benchmarks/robustness_matrix              # 5 triplets per case
//   build/benchmarks/robustness_matrix --triplets 2 --cases clean,all
//   build/benchmarks/robustness_matrix --settings default,l1,previous
//   build/benchmarks/robustness_matrix --seed_offset 100 --alt_terrain
//   build/benchmarks/robustness_matrix --split val --seed_offset 7  # held out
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
DEFINE_string(settings, "default,previous",
              "Comma-separated solver settings, one MAE and one time column "
              "each (see the file comment).");
DEFINE_int32(threads, 2, "Threads for simulator and solver.");
DEFINE_string(recipes, FLS3D_SOURCE_DIR "/datasets/recipes",
              "Folder of the motion recipes.");
DEFINE_int32(seed_offset, 0,
             "Added to the recipe's seed and its test terrain seeds: another "
             "set of the same recipe, so that defaults are not tuned to one.");
DEFINE_string(split, "test",
              "The recipes' split to simulate (train, val or test): another "
              "split is a held-out set.");
DEFINE_bool(alt_terrain, false,
            "Another terrain recipe: twice the relief, half the feature "
            "size, stronger albedo patches.");
// Candidate defaults, applied to the `default` setting only.
DEFINE_double(lambda_s, -1.0,
              "The default setting's smoothness weight (< 0 = the library's).");
DEFINE_int32(gain_range_nodes, 0,
             "The default setting's gain-field nodes along range (0 = the "
             "library's).");
DEFINE_int32(max_iterations, -1,
             "The default setting's iterations per level (< 0 = the "
             "library's).");
DEFINE_double(beam_regressor_smoothing_px, -1.0,
              "The default setting's GainFieldOptions::"
              "beam_regressor_smoothing_px (< 0 = the library's).");
DEFINE_int32(finer_level_rounds, 0,
             "The default setting's refinement rounds at the finer level "
             "(0 = the library's).");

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

// The solver options of setting `name`; false for an unknown name.
bool SettingOptions(const std::string& name, ElevationSolverOptions* options) {
  *options = ElevationSolverOptions();
  if (name == "default") {
    if (FLAGS_lambda_s >= 0.0) options->lambda_s = FLAGS_lambda_s;
    if (FLAGS_gain_range_nodes > 0) {
      options->gain_field.range_nodes = FLAGS_gain_range_nodes;
    }
    if (FLAGS_max_iterations >= 0) {
      options->max_iterations = FLAGS_max_iterations;
    }
    if (FLAGS_finer_level_rounds > 0) {
      options->finer_level_rounds = FLAGS_finer_level_rounds;
    }
    if (FLAGS_beam_regressor_smoothing_px >= 0.0) {
      options->gain_field.beam_regressor_smoothing_px =
          FLAGS_beam_regressor_smoothing_px;
    }
  } else if (name == "library") {
    // ElevationSolverOptions() as they are: the default setting's
    // candidate flags left out.
  } else if (name == "previous") {
    *options = PreviousSolverDefaults();
  } else if (name == "l1") {
    options->sweep.cost = SweepCost::kL1;
  } else if (name == "zncc") {
    options->sweep.cost = SweepCost::kZncc;
  } else if (name == "two_rounds") {
    options->finer_level_rounds = 2;
  } else if (name == "no_instruments") {
    options->gain_field.beam_regressor_smoothing_px = 0.0;
  } else if (name == "beam" || name == "nobeam") {
    options->gain_field.beam_pattern = name == "beam";
  } else {
    return false;
  }
  options->num_threads = FLAGS_threads;
  return true;
}

struct CaseResult {
  // Per setting, per triplet.
  std::vector<std::vector<double>> mae_rad, seconds;
  // The first setting's self-check (solver/photometric_fit.h).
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
  recipe.seed += FLAGS_seed_offset;
  for (SplitSpec& split : recipe.splits) {
    for (uint64_t& seed : split.terrain_seeds) seed += FLAGS_seed_offset;
  }
  if (FLAGS_alt_terrain) {
    recipe.terrain.relief_m *= 2.0;
    recipe.terrain.feature_size_m *= 0.5;
    recipe.albedo.patch_amplitude *= 1.5;
  }
  if (!ApplyCase(name, &recipe)) {
    *error = "--cases: unknown case '" + name + "'";
    return false;
  }
  GenerateOptions generate;
  generate.split = FLAGS_split;
  generate.triplets = FLAGS_triplets;
  generate.num_threads = FLAGS_threads;
  GenerateSummary generated;
  if (!GenerateSequence(recipe, generate, folder, &generated, error)) {
    return false;
  }
  Sequence sequence;
  if (!LoadSequence(folder, &sequence, error)) return false;
  const SonarModel sonar(sequence.sonar);
  std::vector<ElevationSolverOptions> settings;
  for (const std::string& setting : SplitList(FLAGS_settings)) {
    settings.emplace_back();
    if (!SettingOptions(setting, &settings.back())) {
      *error = "--settings: unknown setting '" + setting + "'";
      return false;
    }
  }
  result->mae_rad.assign(settings.size(), {});
  result->seconds.assign(settings.size(), {});
  for (const Triplet& triplet : sequence.triplets) {
    TripletData data;
    if (!LoadTripletData(sequence, triplet, sonar, &data, error)) return false;
    for (size_t k = 0; k < settings.size(); ++k) {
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

// The table's header: an MAE and a solve-time column per setting, the
// first setting's time over the second's (median of the per-triplet
// ratios, solved back to back) and the first setting's self-check.
std::string Header(const std::vector<std::string>& settings) {
  std::string names = "| motion | case |", rule = "|---|---|";
  for (const std::string& s : settings) names += " " + s + " MAE [rad] |";
  for (const std::string& s : settings) names += " " + s + " solve [s] |";
  if (settings.size() > 1) names += " time ratio |";
  names += " fit scale ratio | flat share | poor fits |\n";
  const size_t columns = 2 * settings.size() + (settings.size() > 1) + 3;
  for (size_t c = 0; c < columns; ++c) rule += "---|";
  return names + rule + "\n";
}

// Each setting's MAE of each triplet, in the sequence's order: what the
// median hides (one triplet in a basin moves it little).
std::string PerTriplet(const CaseResult& r) {
  std::string lines;
  for (const std::vector<double>& setting : r.mae_rad) {
    lines += "  per triplet [rad]:";
    for (double mae : setting) lines += " " + Fixed(mae, 4);
    lines += "\n";
  }
  return lines;
}

std::string Row(const std::string& motion, const std::string& name,
                const CaseResult& r) {
  auto cell = [&](const std::vector<double>& v, int digits) {
    return v.empty() ? std::string("-") : Fixed(MedianOf(v), digits);
  };
  std::string row = "| " + motion + " | " + name + " |";
  for (const auto& mae : r.mae_rad) row += " " + cell(mae, 4) + " |";
  for (const auto& seconds : r.seconds) row += " " + cell(seconds, 2) + " |";
  if (r.seconds.size() > 1) {
    std::vector<double> ratios;
    for (size_t t = 0; t < r.seconds[0].size(); ++t) {
      ratios.push_back(r.seconds[0][t] / r.seconds[1][t]);
    }
    row += " " + cell(ratios, 2) + " |";
  }
  return row + " " + cell(r.scale_ratio, 2) + " | " + cell(r.flat_share, 3) +
         " | " + std::to_string(r.poor) + "/" +
         std::to_string(r.scale_ratio.size()) + " |\n";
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
  md << Header(SplitList(FLAGS_settings));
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
      md << Row(motion, name, r);
      std::cerr << Row(motion, name, r) << PerTriplet(r);
    }
  }
  md << "\nMedians over " << FLAGS_triplets << " " << FLAGS_split
     << " triplets per case (seed offset " << FLAGS_seed_offset
     << (FLAGS_alt_terrain ? ", alt terrain" : "") << "), 512x128; wall time "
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
