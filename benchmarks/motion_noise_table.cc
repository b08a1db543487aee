// Issue 16's benchmark: elevation MAE against navigation noise, with and
// without refine_motion. For each motion recipe it simulates the test split
// (the recipe's sonar and noise), perturbs each source's source_from_target
// per axis with Gaussian errors (σ_rot about the source's x, y, z; σ_trans
// along them), solves every triplet both ways and prints Markdown rows: the
// median MAE [rad], the mean |error| of each motion component before and
// after refinement, and the median solve time.
//
//   build/benchmarks/motion_noise_table                 # 5 triplets, wx,tz
//   build/benchmarks/motion_noise_table --triplets 2 --levels 0:0,0.3:0.005
//
// t_z triplets are solved with the photometric compensation, as `fls3d
// solve --compensation` (their brightness changes between views).
#include <gflags/gflags.h>
#include <glog/logging.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include "datasets/dataset_generator.h"
#include "datasets/recipe.h"
#include "eval/elevation_error.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_objective.h"
#include "solver/elevation_solver.h"
#include "solver/motion_block.h"
#include "solver/motion_posterior.h"
#include "solver/motion_prior_weight.h"
#include "solver/photometric_fit.h"
#include "util/statistics.h"

DEFINE_int32(triplets, 5, "Test triplets per motion.");
DEFINE_string(motions, "wx,tz", "Comma-separated recipe names.");
DEFINE_string(levels, "0:0,0.1:0.002,0.3:0.005",
              "Comma-separated noise levels ROT_DEG:TRANS_M (per axis σ).");
DEFINE_int32(rows, 0, "Range bins; 0 = the recipe's.");
DEFINE_int32(cols, 0, "Beams; 0 = the recipe's.");
DEFINE_int32(seed, 16, "Seed of the pose perturbations.");
DEFINE_int32(threads, 2, "Solver threads.");
DEFINE_double(prior_weight, 1.0,
              "ElevationSolverOptions::motion_prior_weight.");
DEFINE_double(prior_scale, 1.0,
              "Multiplies the prior's sigma (e.g. 1e-3: a tight prior).");
DEFINE_bool(calibrate, true, "ElevationSolverOptions::calibrate_motion_prior.");
DEFINE_string(recipes, FLS3D_SOURCE_DIR "/datasets/recipes",
              "Folder of the motion recipes.");
DEFINE_string(variants, "start",
              "Comma-separated refine_motion variants, each solved beside "
              "the given poses: 'start' (the prior's weight measured at each "
              "level's start), 'alignN' (after N motion-only iterations, the "
              "aligned motions starting the level), 'weightN' (the same, the "
              "level starting from its given motions), 'coarse' (motions "
              "refined at the coarsest level only), and '+' joins, e.g. "
              "'align3+coarse'.");
DEFINE_string(split, "test", "The recipe's split to simulate.");
DEFINE_int32(seed_offset, 0, "GenerateOptions::seed_offset.");
DEFINE_bool(bound, true,
            "Also print the elevation error the refined motions' posterior "
            "implies (motion_posterior.h), F-inflated as the prior's weight.");

namespace fls3d {
namespace {

double Now() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::string> Split(const std::string& s, char by) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, by)) out.push_back(item);
  return out;
}

struct Cell {
  std::vector<double> mae, seconds;
  // The finest level's Jacobian evaluations and linear solves, the coarser
  // levels (all stages) and the motion posterior [s].
  std::vector<double> jacobian, linear, pyramid, posterior;
  MotionVector error_sum = MotionVector::Zero();  // Σ |ξ - ξ_true|
  int motions = 0;
  // The posterior's implied elevation error (motion_posterior.h) and the
  // prior σ / posterior σ per component, per triplet.
  std::vector<double> implied_mae;
  std::vector<double> implied_of_component[6];
  std::vector<double> sigma_ratio[6];
  std::vector<double> sigma_ratio_unit[6];  // the solver's own, F = 1
};

// A refine_motion variant of --variants.
struct Variant {
  std::string name;
  int alignment_iterations = 0;
  bool alignment_starts_level = true;
  bool coarsest_only = false;
};

Variant ParseVariant(const std::string& name) {
  Variant v;
  v.name = name;
  std::stringstream in(name);
  std::string part;
  while (std::getline(in, part, '+')) {
    if (part == "start") {
    } else if (part == "coarse") {
      v.coarsest_only = true;
    } else if (part.rfind("align", 0) == 0) {
      v.alignment_iterations = std::stoi(part.substr(5));
    } else if (part.rfind("weight", 0) == 0) {
      v.alignment_iterations = std::stoi(part.substr(6));
      v.alignment_starts_level = false;
    } else {
      LOG(FATAL) << "--variants: unknown '" << part << "'";
    }
  }
  return v;
}

// The posterior at the refined solution, F-inflated (the prior's weight
// F s², motion_prior_weight.h): the elevation error the motions' remaining
// uncertainty implies, and each component's prior σ / posterior σ.
void ImpliedError(const ElevationSolverOptions& options,
                  const ElevationProblemData& data,
                  const ElevationSolution& solution, Cell* cell) {
  const int rows = solution.elevation_rad.rows();
  const int cols = solution.elevation_rad.cols();
  UnknownIndex index(rows, cols);
  std::vector<double> phi;
  for (size_t p = 0; p < static_cast<size_t>(rows) * cols; ++p) {
    if (!solution.solved[p]) continue;
    index.Add(p);
    phi.push_back(solution.elevation_rad.data()[p]);
  }
  ElevationSolverOptions at = options;
  at.motion_coarsest_level_only = false;
  ElevationObjective objective(at, data, std::move(index), std::move(phi),
                               solution.source_from_target);
  if (at.photometric_compensation) objective.FitCompensation();
  std::vector<GainField> fields;
  if (at.photometric_model) {
    FitGainFields(at.gain_field, data, objective.warps(), &objective.cache(),
                  &fields);
  }
  const double inflation =
      MeasureMotionPriorWeights(&objective).PosteriorInflation();
  MotionPosterior posterior;
  std::string error;
  CHECK(MotionPosteriorOf(&objective, inflation, &posterior, &error)) << error;
  cell->implied_mae.push_back(posterior.elevation_error.mean_abs_error_rad);
  for (int k = 0; k < 6; ++k) {
    cell->implied_of_component[k].push_back(
        posterior.elevation_error.mean_abs_error_of_component_rad[k]);
    double ratio = 0.0;
    for (const SourceMotionPosterior& s : posterior.sources) {
      ratio +=
          s.prior_sigma[k] / s.posterior_sigma[k] / posterior.sources.size();
    }
    cell->sigma_ratio[k].push_back(ratio);
  }
}

std::vector<std::string> bound_rows;  // printed after the main table

Rigid3d Perturb(const Rigid3d& m, const MotionVector& xi) {
  return Rigid3d(
      RigidFromRotationVector(xi.head<3>(), Eigen::Vector3d::Zero()).rotation *
          m.rotation,
      m.translation + xi.tail<3>());
}

void RunMotion(const std::string& motion, const std::string& folder) {
  Recipe recipe;
  std::string error;
  CHECK(ReadRecipe(FLAGS_recipes + "/" + motion + ".json", &recipe, &error))
      << error;
  if (FLAGS_rows > 0) recipe.sonar.num_range_bins = FLAGS_rows;
  if (FLAGS_cols > 0) recipe.sonar.num_beams = FLAGS_cols;
  GenerateOptions generate;
  generate.triplets = FLAGS_triplets;
  generate.split = FLAGS_split;
  generate.num_threads = FLAGS_threads;
  recipe.seed += FLAGS_seed_offset;
  for (SplitSpec& split : recipe.splits) {
    for (uint64_t& seed : split.terrain_seeds) seed += FLAGS_seed_offset;
  }
  GenerateSummary generated;
  const std::string sequence_folder = folder + "/" + motion;
  CHECK(GenerateSequence(recipe, generate, sequence_folder, &generated, &error))
      << error;
  Sequence sequence;
  CHECK(LoadSequence(sequence_folder, &sequence, &error)) << error;
  const SonarModel sonar(sequence.sonar);
  std::vector<Variant> variants;
  for (const std::string& name : Split(FLAGS_variants, ',')) {
    variants.push_back(ParseVariant(name));
  }
  for (const std::string& level : Split(FLAGS_levels, ',')) {
    const std::vector<std::string> parts = Split(level, ':');
    CHECK_EQ(parts.size(), 2u) << "--levels: " << level;
    const double rot_rad = DegToRad(std::stod(parts[0]));
    const double trans_m = std::stod(parts[1]);
    Cell plain;
    std::vector<Cell> refined(variants.size());
    MotionVector before_sum = MotionVector::Zero();
    std::mt19937 random(FLAGS_seed);
    std::normal_distribution<double> normal;
    for (const Triplet& triplet : sequence.triplets) {
      TripletData data;
      CHECK(LoadTripletData(sequence, triplet, sonar, &data, &error)) << error;
      std::vector<Rigid3d> exact;
      for (ElevationSource& s : data.problem.sources) {
        exact.push_back(s.source_from_target);
        MotionVector xi;
        for (int k = 0; k < 6; ++k) {
          xi[k] = normal(random) * (k < 3 ? rot_rad : trans_m);
        }
        s.source_from_target = Perturb(s.source_from_target, xi);
        before_sum += xi.cwiseAbs();
      }
      for (int run = -1; run < static_cast<int>(variants.size()); ++run) {
        const bool refine = run >= 0;
        ElevationSolverOptions options;
        options.num_threads = FLAGS_threads;
        options.photometric_compensation = motion == "tz";
        options.refine_motion = refine;
        options.motion_prior_weight = FLAGS_prior_weight;
        options.calibrate_motion_prior = FLAGS_calibrate;
        options.motion_prior_rotation_rad *= FLAGS_prior_scale;
        options.motion_prior_translation_m *= FLAGS_prior_scale;
        if (refine) {
          options.motion_alignment_iterations =
              variants[run].alignment_iterations;
          options.motion_alignment_starts_level =
              variants[run].alignment_starts_level;
          options.motion_coarsest_level_only = variants[run].coarsest_only;
        }
        ElevationSolution solution;
        SolveSummary summary;
        const double t0 = Now();
        CHECK(
            SolveElevation(options, data.problem, &solution, &summary, &error))
            << error;
        Cell& cell = refine ? refined[run] : plain;
        cell.seconds.push_back(Now() - t0);
        cell.jacobian.push_back(summary.jacobian_seconds);
        cell.linear.push_back(summary.linear_solver_seconds);
        cell.pyramid.push_back(summary.pyramid_seconds);
        cell.posterior.push_back(summary.motion_posterior_seconds);
        cell.mae.push_back(
            CompareElevation(solution.elevation_rad, data.truth_elevation_rad)
                .mae_rad);
        for (size_t s = 0; s < exact.size(); ++s) {
          const Rigid3d& estimate =
              refine ? solution.source_from_target[s]
                     : data.problem.sources[s].source_from_target;
          cell.error_sum += MotionDifference(estimate, exact[s]).cwiseAbs();
          ++cell.motions;
        }
        if (refine && FLAGS_bound) {
          ImpliedError(options, data.problem, solution, &cell);
          for (int k = 0; k < 6; ++k) {
            double ratio = 0.0;
            for (const SourceMotionPosterior& p : solution.motion_posterior) {
              ratio += p.prior_sigma[k] / p.posterior_sigma[k] /
                       solution.motion_posterior.size();
            }
            cell.sigma_ratio_unit[k].push_back(ratio);
          }
        }
      }
    }
    auto components = [&](const MotionVector& sum, int n) {
      std::ostringstream s;
      for (int k = 0; k < 6; ++k) {
        const double v = sum[k] / n;
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), " %.3f",
                      k < 3 ? RadToDeg(v) : 1000.0 * v);
        s << buffer << (k < 5 ? " |" : "");
      }
      return s.str();
    };
    auto cuts = [&](const MotionVector& after) {
      std::ostringstream s;
      for (int k = 0; k < 6; ++k) {
        char buffer[32];
        std::snprintf(buffer, sizeof(buffer), " %.2f",
                      after[k] > 0.0 ? before_sum[k] / after[k] : 0.0);
        s << buffer << (k < 5 ? " |" : "");
      }
      return s.str();
    };
    const double plain_s = MedianWithoutNaN(plain.seconds);
    for (size_t run = 0; run < variants.size(); ++run) {
      const Cell& cell = refined[run];
      std::printf(
          "| %s | %s°, %s m | %s | %.4f | %.4f | %s | %s | %s | %.2f | %.2f | "
          "%.2f | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f / %.2f |\n",
          motion.c_str(), parts[0].c_str(), parts[1].c_str(),
          variants[run].name.c_str(), MedianWithoutNaN(plain.mae),
          MedianWithoutNaN(cell.mae),
          components(before_sum, plain.motions).c_str(),
          components(cell.error_sum, cell.motions).c_str(),
          cuts(cell.error_sum).c_str(), plain_s, MedianWithoutNaN(cell.seconds),
          MedianWithoutNaN(cell.seconds) / plain_s,
          MedianWithoutNaN(plain.pyramid), MedianWithoutNaN(plain.jacobian),
          MedianWithoutNaN(plain.linear), MedianWithoutNaN(cell.pyramid),
          MedianWithoutNaN(cell.jacobian), MedianWithoutNaN(cell.linear),
          MedianWithoutNaN(cell.posterior));
      std::fflush(stdout);
      if (!FLAGS_bound) continue;
      std::ostringstream row;
      char buffer[64];
      std::snprintf(buffer, sizeof(buffer), "| %s | %s°, %s m | %s | %.4f |",
                    motion.c_str(), parts[0].c_str(), parts[1].c_str(),
                    variants[run].name.c_str(), MedianWithoutNaN(cell.mae));
      row << buffer;
      std::snprintf(buffer, sizeof(buffer), " %.4f |",
                    MedianWithoutNaN(cell.implied_mae));
      row << buffer;
      for (int k = 0; k < 6; ++k) {
        std::vector<double> v = cell.implied_of_component[k];
        std::snprintf(buffer, sizeof(buffer), " %.4f |", MedianWithoutNaN(v));
        row << buffer;
      }
      for (int k = 0; k < 6; ++k) {
        std::vector<double> v = cell.sigma_ratio[k];
        std::snprintf(buffer, sizeof(buffer), " %.2f |", MedianWithoutNaN(v));
        row << buffer;
      }
      for (int k = 0; k < 6; ++k) {
        std::vector<double> v = cell.sigma_ratio_unit[k];
        std::snprintf(buffer, sizeof(buffer), " %.1f |", MedianWithoutNaN(v));
        row << buffer;
      }
      bound_rows.push_back(row.str());
    }
  }
}

}  // namespace
}  // namespace fls3d

int main(int argc, char** argv) {
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  const std::string folder =
      (std::filesystem::temp_directory_path() /
       ("fls3d_motion_noise_" + std::to_string(::getpid())))
          .string();
  std::printf(
      "| motion | pose noise (σ per axis) | variant | median MAE, given poses "
      "[rad] | median MAE, refine_motion [rad] | mean error before: ω_x | "
      "ω_y | ω_z [°] | t_x | t_y | t_z [mm] | after: ω_x | ω_y | ω_z [°] | "
      "t_x | t_y | t_z [mm] | cut (before / after): ω_x | ω_y | ω_z | t_x | "
      "t_y | t_z | median s, given | median s, refined | ratio | given: "
      "pyramid / Jacobian / linear [s] | refined: pyramid / Jacobian / "
      "linear / posterior [s] |\n");
  std::string separator = "|";
  for (int c = 0; c < 27; ++c) separator += "---|";
  std::printf("%s\n", separator.c_str());
  for (const std::string& motion : fls3d::Split(FLAGS_motions, ',')) {
    fls3d::RunMotion(motion, folder);
  }
  if (!fls3d::bound_rows.empty()) {
    std::printf(
        "\n| motion | pose noise | variant | median MAE, refined [rad] | "
        "implied by the motion posterior [rad] | of which ω_x | ω_y | ω_z | "
        "t_x | t_y | t_z | prior σ / posterior σ, F-inflated: ω_x | ω_y | ω_z "
        "| t_x | t_y | t_z | the same, F = 1 (the report's): ω_x | ω_y | ω_z "
        "| t_x | t_y | t_z |\n");
    separator = "|";
    for (int c = 0; c < 23; ++c) separator += "---|";
    std::printf("%s\n", separator.c_str());
    for (const std::string& row : fls3d::bound_rows) {
      std::printf("%s\n", row.c_str());
    }
  }
  std::filesystem::remove_all(folder);
  return 0;
}
