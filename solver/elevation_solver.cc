#include "solver/elevation_solver.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "solver/ceres_options.h"
#include "solver/elevation_objective.h"
#include "solver/elevation_pyramid.h"
#include "solver/enum_names.h"
#include "solver/inverse_warp.h"
#include "solver/motion_posterior.h"
#include "solver/motion_prior_weight.h"
#include "solver/photometric_cost.h"
#include "solver/pixel_data_cost.h"
#include "solver/smoothness_cost.h"
#include "solver/speckle_filter.h"
#include "solver/ssim_cost.h"
#include "solver/unknown_index.h"
#include "solver/warp_cache.h"
#include "util/check_error.h"

namespace fls3d {

using check::Fail;
using check::Num;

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
  // The residuals' measured pooling inflation F (mean over the sources): with
  // F = 1 the posterior treated correlated pixels as independent and claimed
  // 33-115x cuts of t_x and t_y where 1.8-2.3x were measured; with F it
  // predicts 1.1-10x (benchmarks/motion_noise_results.md, issue 16).
  const double inflation =
      MeasureMotionPriorWeights(objective).PosteriorInflation();
  MotionPosterior posterior;
  if (!MotionPosteriorOf(objective, inflation, &posterior, error)) return false;
  solution->motion_posterior = posterior.sources;
  solution->motion_elevation_error = posterior.elevation_error;
  summary->motion_posterior_seconds = posterior.seconds;
  return true;
}

}  // namespace

namespace {

// In the order of the Check() message before the enum (sparse first).
constexpr EnumNames<LinearSolver, 3> kLinearSolverNames = {{
    {LinearSolver::kSparseNormalCholesky, "sparse_normal_cholesky"},
    {LinearSolver::kEigenSparseNormalCholesky, "eigen_sparse_normal_cholesky"},
    {LinearSolver::kCgnr, "cgnr"},
}};

}  // namespace

const char* ToString(LinearSolver solver) {
  return NameOf(kLinearSolverNames, solver);
}

bool LinearSolverFromString(const std::string& name, LinearSolver* solver,
                            std::string* error) {
  return ValueOf(kLinearSolverNames, "linear_solver", name, solver, error);
}

namespace {

// True for a finite value above zero (false for NaN).
bool Positive(double v) { return v > 0.0 && std::isfinite(v); }
bool NonNegative(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

bool ElevationSolverOptions::Check(std::string* error) const {
  if (!(beta >= 0.0 && beta <= 1.0)) {
    return Fail(error, "beta = " + Num(beta) + " must be in [0, 1]");
  }
  if (!NonNegative(lambda_r)) {
    return Fail(error, "lambda_r = " + Num(lambda_r) + " must be >= 0");
  }
  if (!NonNegative(lambda_s)) {
    return Fail(error, "lambda_s = " + Num(lambda_s) + " must be >= 0");
  }
  if (!Positive(photometric_l1_scale)) {
    return Fail(error, "photometric_l1_scale = " + Num(photometric_l1_scale) +
                           " must be > 0");
  }
  if (!Positive(smoothness_l1_scale)) {
    return Fail(error, "smoothness_l1_scale = " + Num(smoothness_l1_scale) +
                           " must be > 0");
  }
  if (!std::isfinite(initial_elevation_rad)) {
    return Fail(error, "initial_elevation_rad = " + Num(initial_elevation_rad) +
                           " must be finite");
  }
  LinearSolver known;
  if (!LinearSolverFromString(ToString(linear_solver), &known, nullptr)) {
    return Fail(error, "linear_solver = " +
                           std::to_string(static_cast<int>(linear_solver)) +
                           " is not a LinearSolver");
  }
  if (max_iterations < 0) {
    return Fail(error, "max_iterations = " + std::to_string(max_iterations) +
                           " must be >= 0");
  }
  if (!(function_tolerance > 0.0)) {
    return Fail(error, "function_tolerance = " + Num(function_tolerance) +
                           " must be > 0");
  }
  if (photometric_compensation && !use_warp_cache) {
    return Fail(error, "photometric_compensation needs use_warp_cache");
  }
  if (photometric_model && !use_warp_cache) {
    return Fail(error, "photometric_model needs use_warp_cache");
  }
  if (finer_level_rounds < 1 || finer_level_rounds > 8) {
    return Fail(error,
                "finer_level_rounds = " + std::to_string(finer_level_rounds) +
                    " must be in [1, 8]");
  }
  if (compensation_bands < 1) {
    return Fail(error,
                "compensation_bands = " + std::to_string(compensation_bands) +
                    " must be >= 1");
  }
  if (!NonNegative(speckle_smoothing_px)) {
    return Fail(error, "speckle_smoothing_px = " + Num(speckle_smoothing_px) +
                           " must be >= 0");
  }
  if (!NonNegative(speckle_min_relative_noise)) {
    return Fail(error, "speckle_min_relative_noise = " +
                           Num(speckle_min_relative_noise) + " must be >= 0");
  }
  if (pyramid_levels < 1) {
    return Fail(error, "pyramid_levels = " + std::to_string(pyramid_levels) +
                           " must be >= 1");
  }
  if (refine_motion && (!use_warp_cache || (use_ssim && beta > 0.0 &&
                                            !ssim_constant_elevation_window))) {
    return Fail(error,
                "refine_motion needs use_warp_cache and "
                "ssim_constant_elevation_window");
  }
  if (!Positive(motion_prior_rotation_rad)) {
    return Fail(error, "motion_prior_rotation_rad = " +
                           Num(motion_prior_rotation_rad) + " must be > 0");
  }
  if (!Positive(motion_prior_translation_m)) {
    return Fail(error, "motion_prior_translation_m = " +
                           Num(motion_prior_translation_m) + " must be > 0");
  }
  if (!Positive(motion_prior_weight)) {
    return Fail(error, "motion_prior_weight = " + Num(motion_prior_weight) +
                           " must be > 0");
  }
  if (motion_alignment_iterations < 0) {
    return Fail(error, "motion_alignment_iterations = " +
                           std::to_string(motion_alignment_iterations) +
                           " must be >= 0");
  }
  if (num_threads < 1) {
    return Fail(error, "num_threads = " + std::to_string(num_threads) +
                           " must be >= 1");
  }
  std::string why;
  if (!sweep.Check(&why)) return Fail(error, "sweep." + why);
  if (!gain_field.Check(&why)) return Fail(error, "gain_field." + why);
  if (!fit.Check(&why)) return Fail(error, "fit." + why);
  return true;
}

ElevationSolverOptions PreviousSolverDefaults() {
  ElevationSolverOptions options;
  options.photometric_model = false;
  options.speckle_smoothing_px = 0.0;
  options.sweep.cost = SweepCost::kL1;
  options.finer_level_rounds = 1;
  options.gain_field.beam_regressor_smoothing_px = 0.0;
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

// What the coarser pyramid levels hand this one: a start, empty when there
// is none (no pyramid, too small to halve, or the coarser level failed).
struct CoarseStart {
  Image elevation_rad;
  std::vector<Rigid3d> motion;  // refine_motion: the coarse level's
};

bool SolveLevel(const ElevationSolverOptions& options,
                const ElevationProblemData& given,
                const ElevationProblemData& data, ElevationSolution* solution,
                SolveSummary* summary, std::string* error);

// The options and data, and whether this Ceres can run the linear solver.
bool CheckSolveInputs(const ElevationSolverOptions& options,
                      const ElevationProblemData& data, std::string* error) {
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
      options.linear_solver == LinearSolver::kSparseNormalCholesky &&
      !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    *error =
        "linear_solver 'sparse_normal_cholesky' needs Ceres built with "
        "SuiteSparse, which this Ceres lacks; use linear_solver 'cgnr'";
    return false;
  }
  return true;
}

// Stage 0: the coarser levels of the pyramid (recursively), whose solution,
// upsampled, starts this level. A failed coarser level is recorded in the
// summary and logged, and this level starts from the sweep instead.
// `start`: when this level began (the pyramid's time counts from it).
CoarseStart SolveCoarserLevels(const ElevationSolverOptions& options,
                               const ElevationProblemData& data, double start,
                               SolveSummary* summary) {
  CoarseStart coarse_start;
  CoarseProblem coarse;
  if (options.pyramid_levels <= 1 || !HalveProblem(data, &coarse)) {
    return coarse_start;
  }
  ElevationSolverOptions coarse_options = options;
  coarse_options.pyramid_levels = options.pyramid_levels - 1;
  ElevationSolution coarse_solution;
  SolveSummary coarse_summary;
  std::string coarse_error;
  const bool solved =
      SolveLevel(coarse_options, coarse.data, coarse.data, &coarse_solution,
                 &coarse_summary, &coarse_error);
  summary->pyramid_seconds = Now() - start;
  // The even coarser levels' failures first.
  summary->failed_pyramid_levels = coarse_summary.failed_pyramid_levels;
  if (!solved) {
    const std::string failure =
        std::to_string(coarse.data.target.rows()) + "x" +
        std::to_string(coarse.data.target.cols()) + ": " + coarse_error;
    LOG(WARNING) << "pyramid level " << failure
                 << "; the finer level starts from the sweep";
    summary->failed_pyramid_levels.push_back(failure);
    return coarse_start;
  }
  coarse_start.elevation_rad = UpsampleElevation(
      coarse_solution.elevation_rad, data.target.rows(), data.target.cols());
  coarse_start.motion = coarse_solution.source_from_target;
  return coarse_start;
}

// Stage 1: the sweep's initial elevations (without a coarse start), and
// which mask pixels any source sees.
ElevationSweepResult InitialSweep(const ElevationSolverOptions& options,
                                  const ElevationProblemData& data,
                                  const CoarseStart& coarse) {
  ElevationSweepResult sweep;
  ElevationSweepOptions sweep_options = options.sweep;
  sweep_options.num_threads = options.num_threads;
  if (coarse.elevation_rad.empty()) {
    SweepElevation(sweep_options, data, &sweep);
  } else {
    FindSeenPixels(sweep_options, data, &sweep.seen);
  }
  return sweep;
}

// Stage 2: the unknowns, the seen mask pixels, and their starts: the coarse
// solution where it exists, else the sweep (when on), else the constant
// start. Counts the mask's pixels into `solution`.
void ChooseUnknowns(const ElevationSolverOptions& options,
                    const ElevationProblemData& data,
                    const ElevationSweepResult& sweep,
                    const CoarseStart& coarse, UnknownIndex* index,
                    std::vector<double>* phi, ElevationSolution* solution) {
  const double bound = data.sonar->max_elevation_rad();
  *index = UnknownIndex(data.target.rows(), data.target.cols());
  phi->clear();
  int num_mask = 0, num_unseen = 0;
  for (size_t p = 0; p < index->size(); ++p) {
    if (!data.mask[p]) continue;
    ++num_mask;
    if (!sweep.seen[p]) {
      ++num_unseen;
      continue;
    }
    index->Add(p);
    double start_phi = options.initial_elevation_rad;
    if (!coarse.elevation_rad.empty()) {
      if (std::isfinite(coarse.elevation_rad.data()[p]))
        start_phi = coarse.elevation_rad.data()[p];
    } else if (options.use_sweep) {
      start_phi = sweep.elevation_rad.data()[p];
    }
    phi->push_back(std::min(std::max(start_phi, -bound), bound));
  }
  solution->num_mask_pixels = num_mask;
  solution->num_unseen_pixels = num_unseen;
  solution->num_solved_pixels = static_cast<int>(phi->size());
}

// Stage 3: the Ceres refinement. With compensation, a second round refits
// the gains at the first round's elevations (the sweep's are biased by the
// very brightness change being compensated) and refines again. The
// photometric model runs in rounds that share the level's iterations: two
// when this level starts from the sweep, finer_level_rounds when it starts
// from a coarser level's map, the model refitted before each round after
// the first.
int RefinementRounds(const ElevationSolverOptions& options, bool from_sweep) {
  if (options.photometric_compensation) return 2;
  if (!options.photometric_model) return 1;
  return from_sweep ? 2 : options.finer_level_rounds;
}

void Refine(const ElevationSolverOptions& options,
            const ElevationProblemData& data, bool from_sweep,
            ElevationObjective* objective, std::vector<GainField>* gain_fields,
            SolveSummary* summary) {
  ceres::Solver::Options solver_options = CeresSolverOptions(options);
  const double refine_start = Now();
  const int rounds = RefinementRounds(options, from_sweep);
  // The photometric model's rounds share the level's iterations (the error
  // settles long before the cost), so a refit costs no extra Ceres
  // iterations; the first rounds take the remainder.
  const bool split = rounds > 1 && !options.photometric_compensation;
  for (int round = 0; round < rounds; ++round) {
    if (split) {
      solver_options.max_num_iterations =
          options.max_iterations / rounds +
          (round < options.max_iterations % rounds ? 1 : 0);
      if (round > 0 && solver_options.max_num_iterations == 0) break;
    }
    if (round > 0 && options.photometric_compensation) {
      objective->FitCompensation();
    }
    if (round > 0 && options.photometric_model) {
      FitGainFields(options.gain_field, data, objective->warps(),
                    &objective->cache(), gain_fields, options.num_threads);
    }
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver_options, &objective->problem(), &ceres_summary);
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

// The total cost as Ceres counts it (SSIM's constants included), for a
// level without refinement.
double TotalCost(ElevationObjective* objective) {
  objective->cache().Update();
  double total = 0.0;
  objective->problem().Evaluate(ceres::Problem::EvaluateOptions(), &total,
                                nullptr, nullptr, nullptr);
  return total;
}

// Stage 4: the elevation map from the unknowns (clamped to the bounds); a
// non-finite unknown makes the solve unusable.
void ExtractElevation(const ElevationObjective& objective,
                      ElevationSolution* solution, SolveSummary* summary) {
  const UnknownIndex& index = objective.index();
  const double bound = objective.data().sonar->max_elevation_rad();
  solution->elevation_rad = Image(index.rows(), index.cols(),
                                  std::numeric_limits<float>::quiet_NaN());
  solution->solved = Mask(index.rows(), index.cols());
  for (int v = 0; v < index.num_unknowns(); ++v) {
    const double phi = objective.phi()[v];
    if (!std::isfinite(phi)) {
      summary->usable = false;
      continue;
    }
    const size_t p = index.pixel(v);
    solution->elevation_rad.data()[p] =
        static_cast<float>(std::min(std::max(phi, -bound), bound));
    solution->solved[p] = 1;
  }
}

// One pyramid level (and, recursively, the coarser ones) of SolveElevation.
// This level's data term sees `data`: `given` itself, or its images
// speckle-smoothed (speckle_filter.h); the coarser levels are halved from
// `given`.
bool SolveLevel(const ElevationSolverOptions& options,
                const ElevationProblemData& given,
                const ElevationProblemData& data, ElevationSolution* solution,
                SolveSummary* summary, std::string* error) {
  const double start = Now();
  *summary = SolveSummary();
  if (!CheckSolveInputs(options, given, error)) return false;
  const CoarseStart coarse = SolveCoarserLevels(options, given, start, summary);

  const double sweep_start = Now();
  const ElevationSweepResult sweep = InitialSweep(options, data, coarse);
  summary->sweep_seconds = Now() - sweep_start;

  const double setup_start = Now();
  UnknownIndex index;
  std::vector<double> phi;
  ChooseUnknowns(options, data, sweep, coarse, &index, &phi, solution);
  if (phi.empty()) {
    *error =
        "no mask pixel is seen by any source at any elevation: the "
        "sources do not overlap the target view";
    return false;
  }
  ElevationObjective objective(options, data, std::move(index), std::move(phi),
                               coarse.motion);
  if (options.photometric_compensation) objective.FitCompensation();
  std::vector<GainField> gain_fields;
  if (options.photometric_model) {
    FitGainFields(options.gain_field, data, objective.warps(),
                  &objective.cache(), &gain_fields, options.num_threads);
  }
  if (options.refine_motion) {
    PrepareMotionRefinement(options, !coarse.motion.empty(), &objective);
  }
  summary->num_parameters = static_cast<int>(objective.phi().size());
  summary->num_residual_blocks = objective.problem().NumResidualBlocks();
  summary->setup_seconds = Now() - setup_start;

  summary->termination = "NO_REFINEMENT";
  summary->usable = true;
  if (options.use_refinement && summary->num_residual_blocks > 0) {
    Refine(options, data, coarse.elevation_rad.empty(), &objective,
           &gain_fields, summary);
  } else {
    summary->initial_cost = summary->final_cost = TotalCost(&objective);
  }
  objective.TermCosts(&summary->photometric_cost, &summary->ssim_cost,
                      &summary->smoothness_cost);
  ExtractElevation(objective, solution, summary);
  if (options.refine_motion &&
      !RefinedMotions(&objective, solution, summary, error)) {
    return false;
  }
  summary->total_seconds = Now() - start;
  return true;
}

}  // namespace

void UseRefinedMotions(const ElevationSolution& solution,
                       ElevationProblemData* data) {
  const size_t n =
      std::min(data->sources.size(), solution.source_from_target.size());
  for (size_t s = 0; s < n; ++s) {
    data->sources[s].source_from_target = solution.source_from_target[s];
  }
}

double SpeckleSmoothingPx(const ElevationSolverOptions& options,
                          const ElevationProblemData& data,
                          double* relative_noise) {
  const double noise =
      RelativeNoise(data.target, data.mask, kSpeckleMinIntensity);
  if (relative_noise != nullptr) *relative_noise = noise;
  return noise >= options.speckle_min_relative_noise
             ? options.speckle_smoothing_px
             : 0.0;
}

namespace {

// The self-check on `solved`, the images the finest level solved (the
// cost it minimized). Judged on the raw images, the smoothed solutions of
// the robustness matrix's speckled cases looked flat at more pixels (t_z
// speckle: flat share 0.321, 5/5 poor fits, against 0.240 and 2/5 before
// the smoothing; 0.239 and 1/5 judged on the smoothed images).
PhotometricFit FitOnSolvedImages(const ElevationSolverOptions& options,
                                 const ElevationProblemData& solved,
                                 const Image& elevation_rad) {
  return AssessPhotometricFit(
      options.fit, options.photometric_model ? &options.gain_field : nullptr,
      solved, elevation_rad, options.num_threads);
}

}  // namespace

PhotometricFit AssessSolutionFit(const ElevationSolverOptions& options,
                                 const ElevationProblemData& data,
                                 const Image& elevation_rad) {
  const double smoothing_px = SpeckleSmoothingPx(options, data, nullptr);
  if (smoothing_px > 0.0) {
    return FitOnSolvedImages(options, SmoothedProblem(data, smoothing_px),
                             elevation_rad);
  }
  return FitOnSolvedImages(options, data, elevation_rad);
}

bool SolveElevation(const ElevationSolverOptions& options,
                    const ElevationProblemData& data,
                    ElevationSolution* solution, SolveSummary* summary,
                    std::string* error) {
  // The noise is measured before SolveLevel checks the inputs: check first.
  if (!CheckSolveInputs(options, data, error)) return false;
  // The noise measured and the images smoothed once, for the finest level
  // and its self-check.
  const double noise_start = Now();
  double relative_noise = 0.0;
  const double smoothing_px =
      SpeckleSmoothingPx(options, data, &relative_noise);
  ElevationProblemData smoothed;
  if (smoothing_px > 0.0) smoothed = SmoothedProblem(data, smoothing_px);
  const ElevationProblemData& solved = smoothing_px > 0.0 ? smoothed : data;
  const double noise_seconds = Now() - noise_start;
  if (!SolveLevel(options, data, solved, solution, summary, error)) {
    return false;
  }
  summary->relative_noise = relative_noise;
  summary->speckle_smoothing_px = smoothing_px;
  // The self-check of the final level only (the coarser ones are starts).
  const double start = Now();
  if (solution->source_from_target.empty()) {
    summary->fit = FitOnSolvedImages(options, solved, solution->elevation_rad);
  } else {
    // Judged with the navigation's motions, a refined map that fits the
    // images well looked 4.5x worse (motion_refinement_test.cc).
    ElevationProblemData refined = solved;
    UseRefinedMotions(*solution, &refined);
    summary->fit = FitOnSolvedImages(options, refined, solution->elevation_rad);
  }
  summary->fit_seconds = Now() - start;
  summary->total_seconds += noise_seconds + summary->fit_seconds;
  return true;
}

}  // namespace fls3d
