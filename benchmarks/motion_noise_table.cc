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
#include "solver/elevation_solver.h"
#include "solver/motion_block.h"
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
  MotionVector error_sum = MotionVector::Zero();  // Σ |ξ - ξ_true|
  int motions = 0;
};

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
  GenerateSummary generated;
  const std::string sequence_folder = folder + "/" + motion;
  CHECK(GenerateSequence(recipe, generate, sequence_folder, &generated, &error))
      << error;
  Sequence sequence;
  CHECK(LoadSequence(sequence_folder, &sequence, &error)) << error;
  const SonarModel sonar(sequence.sonar);
  for (const std::string& level : Split(FLAGS_levels, ',')) {
    const std::vector<std::string> parts = Split(level, ':');
    CHECK_EQ(parts.size(), 2u) << "--levels: " << level;
    const double rot_rad = DegToRad(std::stod(parts[0]));
    const double trans_m = std::stod(parts[1]);
    Cell plain, refined;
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
      for (bool refine : {false, true}) {
        ElevationSolverOptions options;
        options.num_threads = FLAGS_threads;
        options.photometric_compensation = motion == "tz";
        options.refine_motion = refine;
        options.motion_prior_weight = FLAGS_prior_weight;
        options.calibrate_motion_prior = FLAGS_calibrate;
        options.motion_prior_rotation_rad *= FLAGS_prior_scale;
        options.motion_prior_translation_m *= FLAGS_prior_scale;
        ElevationSolution solution;
        SolveSummary summary;
        const double t0 = Now();
        CHECK(
            SolveElevation(options, data.problem, &solution, &summary, &error))
            << error;
        Cell& cell = refine ? refined : plain;
        cell.seconds.push_back(Now() - t0);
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
    std::printf("| %s | %s°, %s m | %.4f | %.4f | %s | %s | %.2f | %.2f |\n",
                motion.c_str(), parts[0].c_str(), parts[1].c_str(),
                MedianWithoutNaN(plain.mae), MedianWithoutNaN(refined.mae),
                components(before_sum, plain.motions).c_str(),
                components(refined.error_sum, refined.motions).c_str(),
                MedianWithoutNaN(plain.seconds),
                MedianWithoutNaN(refined.seconds));
    std::fflush(stdout);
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
      "| motion | pose noise (σ per axis) | median MAE, given poses [rad] | "
      "median MAE, refine_motion [rad] | mean error before: ω_x | ω_y | ω_z "
      "[°] | t_x | t_y | t_z [mm] | after: ω_x | ω_y | ω_z [°] | t_x | t_y | "
      "t_z [mm] | median s, given | median s, refined |\n");
  std::string separator = "|";
  for (int c = 0; c < 18; ++c) separator += "---|";
  std::printf("%s\n", separator.c_str());
  for (const std::string& motion : fls3d::Split(FLAGS_motions, ',')) {
    fls3d::RunMotion(motion, folder);
  }
  std::filesystem::remove_all(folder);
  return 0;
}
