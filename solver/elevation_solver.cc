#include "solver/elevation_solver.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "solver/elevation_objective.h"
#include "solver/elevation_pyramid.h"
#include "solver/inverse_warp.h"
#include "solver/motion_posterior.h"
#include "solver/photometric_cost.h"
#include "solver/pixel_data_cost.h"
#include "solver/smoothness_cost.h"
#include "solver/ssim_cost.h"
#include "solver/warp_cache.h"

namespace fls3d {
namespace {

double Now() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// The refined motions and their posterior at the solution.
bool RefinedMotions(ElevationObjective* objective, ElevationSolution* solution,
                    SolveSummary* summary, std::string* error) {
  solution->source_from_target.clear();
  solution->motion_correction.clear();
  const std::vector<ElevationSource>& sources = objective->data().sources;
  for (size_t s = 0; s < sources.size(); ++s) {
    const Rigid3d refined =
        RigidFromBlock(objective->motion_blocks()[s].data());
    solution->source_from_target.push_back(refined);
    solution->motion_correction.push_back(
        MotionDifference(refined, sources[s].source_from_target));
  }
  MotionPosterior posterior;
  if (!MotionPosteriorOf(objective, 1.0, &posterior, error)) return false;
  solution->motion_posterior = posterior.sources;
  summary->motion_posterior_seconds = posterior.seconds;
  return true;
}

}  // namespace

bool ElevationSolverOptions::Check(std::string* error) const {
  std::ostringstream s;
  if (!(beta >= 0.0 && beta <= 1.0)) {
    s << "beta = " << beta << " must be in [0, 1]";
  } else if (!(lambda_r >= 0.0) || !std::isfinite(lambda_r)) {
    s << "lambda_r = " << lambda_r << " must be >= 0";
  } else if (!(lambda_s >= 0.0) || !std::isfinite(lambda_s)) {
    s << "lambda_s = " << lambda_s << " must be >= 0";
  } else if (!(photometric_l1_scale > 0.0) ||
             !std::isfinite(photometric_l1_scale)) {
    s << "photometric_l1_scale = " << photometric_l1_scale << " must be > 0";
  } else if (!(smoothness_l1_scale > 0.0) ||
             !std::isfinite(smoothness_l1_scale)) {
    s << "smoothness_l1_scale = " << smoothness_l1_scale << " must be > 0";
  } else if (!std::isfinite(initial_elevation_rad)) {
    s << "initial_elevation_rad = " << initial_elevation_rad
      << " must be finite";
  } else if (linear_solver != "sparse_normal_cholesky" &&
             linear_solver != "eigen_sparse_normal_cholesky" &&
             linear_solver != "cgnr") {
    s << "linear_solver = '" << linear_solver
      << "' must be 'sparse_normal_cholesky', "
         "'eigen_sparse_normal_cholesky' or 'cgnr'";
  } else if (max_iterations < 0) {
    s << "max_iterations = " << max_iterations << " must be >= 0";
  } else if (!(function_tolerance > 0.0)) {
    s << "function_tolerance = " << function_tolerance << " must be > 0";
  } else if (photometric_compensation && !use_warp_cache) {
    s << "photometric_compensation needs use_warp_cache";
  } else if (photometric_model && !use_warp_cache) {
    s << "photometric_model needs use_warp_cache";
  } else if (compensation_bands < 1) {
    s << "compensation_bands = " << compensation_bands << " must be >= 1";
  } else if (pyramid_levels < 1) {
    s << "pyramid_levels = " << pyramid_levels << " must be >= 1";
  } else if (refine_motion &&
             (!use_warp_cache ||
              (use_ssim && beta > 0.0 && !ssim_constant_elevation_window))) {
    s << "refine_motion needs use_warp_cache and "
         "ssim_constant_elevation_window";
  } else if (!(motion_prior_rotation_rad > 0.0) ||
             !std::isfinite(motion_prior_rotation_rad)) {
    s << "motion_prior_rotation_rad = " << motion_prior_rotation_rad
      << " must be > 0";
  } else if (!(motion_prior_translation_m > 0.0) ||
             !std::isfinite(motion_prior_translation_m)) {
    s << "motion_prior_translation_m = " << motion_prior_translation_m
      << " must be > 0";
  } else if (!(motion_prior_weight > 0.0) ||
             !std::isfinite(motion_prior_weight)) {
    s << "motion_prior_weight = " << motion_prior_weight << " must be > 0";
  } else if (num_threads < 1) {
    s << "num_threads = " << num_threads << " must be >= 1";
  } else {
    std::string sub_error;
    if (!sweep.Check(&sub_error)) {
      s << "sweep." << sub_error;
    } else if (!gain_field.Check(&sub_error)) {
      s << "gain_field." << sub_error;
    } else if (!fit.Check(&sub_error)) {
      s << "fit." << sub_error;
    }
  }
  if (error != nullptr) *error = s.str();
  return s.str().empty();
}

ElevationSolverOptions PreviousSolverDefaults() {
  ElevationSolverOptions options;
  options.photometric_model = false;
  return options;
}

std::string SolveSummary::BriefReport() const {
  std::ostringstream s;
  s << "termination " << termination << ", cost " << initial_cost << " -> "
    << final_cost << " (photometric " << photometric_cost << ", ssim "
    << ssim_cost << ", smoothness " << smoothness_cost << "), " << iterations
    << " iterations, " << total_seconds << " s";
  return s.str();
}

namespace {

// One pyramid level (and, recursively, the coarser ones) of SolveElevation.
bool SolveLevel(const ElevationSolverOptions& options,
                const ElevationProblemData& data, ElevationSolution* solution,
                SolveSummary* summary, std::string* error) {
  const double start = Now();
  *summary = SolveSummary();
  std::string why;
  if (!options.Check(&why)) {
    *error = "solver options: " + why;
    return false;
  }
  if (!data.Check(&why)) {
    *error = "problem data: " + why;
    return false;
  }
  if (options.use_refinement &&
      options.linear_solver == "sparse_normal_cholesky" &&
      !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    *error =
        "linear_solver 'sparse_normal_cholesky' needs Ceres built with "
        "SuiteSparse, which this Ceres lacks; use linear_solver 'cgnr'";
    return false;
  }
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const size_t n = static_cast<size_t>(rows) * cols;
  const double bound = sonar.max_elevation_rad();

  // Stage 0: the coarser levels of the pyramid, whose solution starts this
  // one.
  Image coarse_start;
  std::vector<Rigid3d> motion_start;  // refine_motion: the coarse level's
  CoarseProblem coarse;
  if (options.pyramid_levels > 1 && HalveProblem(data, &coarse)) {
    ElevationSolverOptions coarse_options = options;
    coarse_options.pyramid_levels = options.pyramid_levels - 1;
    ElevationSolution coarse_solution;
    SolveSummary coarse_summary;
    std::string coarse_error;
    if (SolveLevel(coarse_options, coarse.data, &coarse_solution,
                   &coarse_summary, &coarse_error)) {
      coarse_start =
          UpsampleElevation(coarse_solution.elevation_rad, rows, cols);
      motion_start = coarse_solution.source_from_target;
    }
    summary->pyramid_seconds = Now() - start;
  }

  // Stage 1: initial elevations, and which pixels any source sees.
  const double sweep_start = Now();
  ElevationSweepResult sweep;
  ElevationSweepOptions sweep_options = options.sweep;
  sweep_options.num_threads = options.num_threads;
  if (coarse_start.empty()) {
    SweepElevation(sweep_options, data, &sweep);
  } else {
    FindSeenPixels(sweep_options, data, &sweep.seen);
  }
  summary->sweep_seconds = Now() - sweep_start;

  // Stage 2: the Ceres problem over the seen mask pixels.
  const double setup_start = Now();
  std::vector<int> index(n, -1);
  std::vector<double> phi;
  int num_mask = 0, num_unseen = 0;
  for (size_t p = 0; p < n; ++p) {
    if (!data.mask[p]) continue;
    ++num_mask;
    if (!sweep.seen[p]) {
      ++num_unseen;
      continue;
    }
    index[p] = static_cast<int>(phi.size());
    // The coarse solution where it exists, else the sweep (when on), else
    // the constant start.
    double start_phi = options.initial_elevation_rad;
    if (!coarse_start.empty()) {
      if (std::isfinite(coarse_start.data()[p]))
        start_phi = coarse_start.data()[p];
    } else if (options.use_sweep) {
      start_phi = sweep.elevation_rad.data()[p];
    }
    phi.push_back(std::min(std::max(start_phi, -bound), bound));
  }
  solution->num_mask_pixels = num_mask;
  solution->num_unseen_pixels = num_unseen;
  solution->num_solved_pixels = static_cast<int>(phi.size());
  if (phi.empty()) {
    *error =
        "no mask pixel is seen by any source at any elevation: the "
        "sources do not overlap the target view";
    return false;
  }

  ElevationObjective objective(options, data, std::move(index), std::move(phi),
                               motion_start);
  ceres::Problem& problem = objective.problem();
  if (options.photometric_compensation) objective.FitCompensation();
  std::vector<GainField> gain_fields;
  if (options.photometric_model) {
    FitGainFields(options.gain_field, data, objective.warps(),
                  &objective.cache(), &gain_fields);
  }
  summary->num_parameters = static_cast<int>(objective.phi().size());
  summary->num_residual_blocks = problem.NumResidualBlocks();
  summary->setup_seconds = Now() - setup_start;

  summary->termination = "NO_REFINEMENT";
  summary->usable = true;
  const bool refine = options.use_refinement && problem.NumResidualBlocks() > 0;
  if (!refine) {
    // The total as Ceres counts it, with SSIM's constants.
    objective.cache().Update();
    double total = 0.0;
    problem.Evaluate(ceres::Problem::EvaluateOptions(), &total, nullptr,
                     nullptr, nullptr);
    summary->initial_cost = summary->final_cost = total;
  }
  if (refine) {
    ceres::Solver::Options solver_options;
    solver_options.minimizer_type = ceres::TRUST_REGION;
    solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    if (options.linear_solver == "eigen_sparse_normal_cholesky") {
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    } else if (options.linear_solver == "cgnr") {
      solver_options.linear_solver_type = ceres::CGNR;
      solver_options.preconditioner_type = ceres::JACOBI;
    } else {
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    }
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = options.function_tolerance;
    solver_options.num_threads = options.num_threads;
    solver_options.minimizer_progress_to_stdout = options.verbose;
    solver_options.logging_type =
        options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
    const double refine_start = Now();
    // With compensation, a second round refits the gains at the first
    // round's elevations (the sweep's are biased by the very brightness
    // change being compensated) and refines again.
    const bool from_sweep = coarse_start.empty();
    const int rounds = options.photometric_compensation ||
                               (options.photometric_model && from_sweep)
                           ? 2
                           : 1;
    // The photometric model's two rounds share the level's iterations (the
    // error settles long before the cost, max_iterations above), so the
    // refit costs no extra Ceres iterations.
    const bool split = rounds == 2 && !options.photometric_compensation;
    const int second = options.max_iterations / 2;
    for (int round = 0; round < rounds; ++round) {
      if (split) {
        solver_options.max_num_iterations =
            round == 0 ? options.max_iterations - second : second;
        if (round > 0 && solver_options.max_num_iterations == 0) break;
      }
      if (round > 0 && options.photometric_compensation) {
        objective.FitCompensation();
      }
      if (round > 0 && options.photometric_model) {
        FitGainFields(options.gain_field, data, objective.warps(),
                      &objective.cache(), &gain_fields);
      }
      ceres::Solver::Summary ceres_summary;
      ceres::Solve(solver_options, &problem, &ceres_summary);
      summary->termination =
          ceres::TerminationTypeToString(ceres_summary.termination_type);
      summary->message = ceres_summary.message;
      if (round == 0) summary->initial_cost = ceres_summary.initial_cost;
      summary->final_cost = ceres_summary.final_cost;
      summary->iterations += static_cast<int>(ceres_summary.iterations.size());
      summary->jacobian_seconds +=
          ceres_summary.jacobian_evaluation_time_in_seconds +
          ceres_summary.residual_evaluation_time_in_seconds;
      summary->linear_solver_seconds +=
          ceres_summary.linear_solver_time_in_seconds;
      summary->usable = ceres_summary.IsSolutionUsable();
    }
    summary->refine_seconds = Now() - refine_start;
  }
  objective.TermCosts(&summary->photometric_cost, &summary->ssim_cost,
                      &summary->smoothness_cost);

  solution->elevation_rad =
      Image(rows, cols, std::numeric_limits<float>::quiet_NaN());
  solution->solved.assign(n, 0);
  const std::vector<int>& unknown = objective.index();
  for (size_t p = 0; p < n; ++p) {
    if (unknown[p] < 0) continue;
    const double v = objective.phi()[unknown[p]];
    if (!std::isfinite(v)) {
      summary->usable = false;
      continue;
    }
    solution->elevation_rad.data()[p] =
        static_cast<float>(std::min(std::max(v, -bound), bound));
    solution->solved[p] = 1;
  }
  if (options.refine_motion &&
      !RefinedMotions(&objective, solution, summary, error)) {
    return false;
  }
  summary->total_seconds = Now() - start;
  return true;
}

}  // namespace

bool SolveElevation(const ElevationSolverOptions& options,
                    const ElevationProblemData& data,
                    ElevationSolution* solution, SolveSummary* summary,
                    std::string* error) {
  if (!SolveLevel(options, data, solution, summary, error)) return false;
  // The self-check of the final level only (the coarser ones are starts).
  const double start = Now();
  summary->fit = AssessPhotometricFit(
      options.fit, options.photometric_model ? &options.gain_field : nullptr,
      data, solution->elevation_rad);
  summary->total_seconds += Now() - start;
  return true;
}

}  // namespace fls3d
