// fls3d solve: the per-frame elevation map of every selected triplet of a
// sequence folder (solver/elevation_solver.h), written with FORMAT.md names.
#include <gflags/gflags.h>

#include <algorithm>
#include <iostream>
#include <thread>

#include "apps/command.h"
#include "apps/common_flags.h"
#include "apps/motion_flags.h"
#include "apps/solver_flags.h"
#include "io/atomic_file.h"
#include "io/sequence.h"
#include "io/triplet_problem.h"
#include "solver/elevation_solver.h"
#include "writers/solve_outputs.h"

DEFINE_double(beta, 0.3, "SSIM share of the reconstruction loss (Eq. 15).");
DEFINE_double(lambda_r, 2.0, "Reconstruction weight λ_r (Eq. 17).");
DEFINE_double(lambda_s, 1.0, "Smoothness weight λ_s (Eq. 17).");
DEFINE_bool(ssim, true, "Use the SSIM term (off: L1 + smoothness only).");
DEFINE_bool(ssim_constant_window, true,
            "SSIM windows warped with the centre's elevation (one parameter "
            "per residual); false = per-pixel elevations (9 parameters).");
DEFINE_int32(pyramid_levels, 2,
             "Coarse-to-fine levels (1 = none); the sweep runs at the "
             "coarsest.");
DEFINE_bool(sweep, true, "Initialize with the discrete elevation sweep.");
DEFINE_bool(refine, true, "Refine with Ceres after initialization.");
DEFINE_int32(sweep_hypotheses, 57, "Elevation hypotheses of the sweep.");
DEFINE_bool(compensation, false,
            "Photometric compensation: affine gain/bias per source and band "
            "of range rows, fitted at the initial elevations.");
DEFINE_bool(photometric_model, true,
            "Smooth per-source gain field (range x azimuth) fitted robustly "
            "with the elevation; false = the solver before issue 14.");
DEFINE_int32(max_iterations, 5, "Ceres iterations at most, per pyramid level.");
DEFINE_string(linear_solver, "eigen_sparse_normal_cholesky",
              "Ceres linear solver: eigen_sparse_normal_cholesky, "
              "sparse_normal_cholesky (SuiteSparse's CHOLMOD) or cgnr.");

namespace fls3d {

bool SolverOptionsFromFlags(ElevationSolverOptions* result,
                            std::string* error) {
  ElevationSolverOptions options;
  options.beta = FLAGS_beta;
  options.lambda_r = FLAGS_lambda_r;
  options.lambda_s = FLAGS_lambda_s;
  options.use_ssim = FLAGS_ssim;
  options.ssim_constant_elevation_window = FLAGS_ssim_constant_window;
  options.use_sweep = FLAGS_sweep;
  options.pyramid_levels = FLAGS_pyramid_levels;
  options.use_refinement = FLAGS_refine;
  options.sweep.num_hypotheses = FLAGS_sweep_hypotheses;
  options.max_iterations = FLAGS_max_iterations;
  options.photometric_compensation = FLAGS_compensation;
  options.photometric_model = FLAGS_photometric_model;
  if (!LinearSolverFromString(FLAGS_linear_solver, &options.linear_solver,
                              error)) {
    return false;
  }
  ApplyMotionFlags(&options);
  options.num_threads =
      FLAGS_threads > 0
          ? FLAGS_threads
          : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  *result = options;
  return true;
}

namespace {
constexpr char kName[] = "solve";
}  // namespace

int RunSolve(int /*argc*/, char** /*argv*/) {
  if (FLAGS_dataset.empty()) return ReportError(kName, "--dataset is required");
  if (FLAGS_output.empty()) return ReportError(kName, "--output is required");
  ElevationSolverOptions options;
  std::string error;
  if (!SolverOptionsFromFlags(&options, &error) || !options.Check(&error)) {
    return ReportError(kName, "flag --" + error);
  }
  Sequence sequence;
  std::vector<Triplet> triplets;
  if (!LoadSequence(FLAGS_dataset, &sequence, &error) ||
      !SelectTriplets(sequence, FLAGS_frame, &triplets, &error)) {
    return ReportError(kName, error);
  }
  const SonarModel sonar(sequence.sonar);
  if (!MakeDirectories(FLAGS_output, &error)) return ReportError(kName, error);
  int failures = 0;
  for (const Triplet& triplet : triplets) {
    TripletData data;
    ElevationSolution solution;
    SolveSummary summary;
    if (!LoadTripletData(sequence, triplet, sonar, &data, &error) ||
        !SolveElevation(options, data.problem, &solution, &summary, &error) ||
        !WriteSolveOutputs(FLAGS_output, triplet.target, sonar,
                           data.problem.target, solution, summary,
                           data.has_truth ? &data.truth_elevation_rad : nullptr,
                           &error)) {
      std::cerr << "fls3d solve: error: frame " << triplet.target << ": "
                << error << std::endl;
      ++failures;
      continue;
    }
    std::cout << triplet.target << ": " << summary.BriefReport();
    if (data.has_truth) {
      const ElevationErrorStats stats =
          CompareElevation(solution.elevation_rad, data.truth_elevation_rad);
      if (stats.num_pixels > 0) {
        std::cout << "; MAE " << stats.mae_rad << " rad over "
                  << stats.num_pixels << " pixels with ground truth";
      } else {
        std::cout << "; MAE undefined: none of the " << stats.num_truth_pixels
                  << " pixels with finite ground truth has an estimate";
      }
    }
    std::cout << std::endl;
    if (summary.fit.poor) {
      std::cout << "warning: frame " << triplet.target
                << ": the photometric model explains the data poorly "
                   "(residual scale "
                << summary.fit.scale_ratio << "x the noise floor, "
                << 100.0 * summary.fit.flat_share
                << "% of pixels no better than a flat map); do not trust "
                   "this elevation map"
                << std::endl;
    }
  }
  return failures == 0 ? 0 : 1;
}

}  // namespace fls3d
