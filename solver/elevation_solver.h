// The per-frame elevation solver: the paper's Eq. 1 and 15-17 minimized
// directly over the target frame's elevation map with Ceres (no network).
//
//   L = λ_r Σ_s Σ_p [β (1 - SSIM_p,s)/2 + (1 - β) |I_t(p) - I_s(π(p, φ))|] / S
//     + λ_s Σ_p [|∂_r E| e^{-|∂_r I_t|} + |∂_θ E| e^{-|∂_θ I_t|}]
//
// over the mask pixels p and the S sources s seeing p. E is the elevation
// map in the paper's normalized units, E = φ / aperture + 1/2 in [0, 1]: the
// network's sigmoid output, which the paper maps linearly to ±aperture/2
// "for further processing" and smooths (Section IV-A, Eq. 16). λ_s = 1 thus
// weighs a change of the whole aperture per pixel like an intensity step of
// 1, independent of the sonar's aperture. Unknowns: one φ per
// mask pixel, bounded to ±aperture/2 with Ceres's parameter bounds (a
// bounded trust region, so the bounds hold exactly; no reparameterization).
// Stages: a discrete elevation sweep (elevation_sweep.h), then Ceres
// refinement; each can be switched off to measure its value.
#ifndef FLS3D_SOLVER_ELEVATION_SOLVER_H_
#define FLS3D_SOLVER_ELEVATION_SOLVER_H_

#include <ceres/context.h>
#include <ceres/solver.h>

#include <cstdint>
#include <string>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/elevation_sweep.h"
#include "solver/gain_field.h"
#include "solver/motion_block.h"
#include "solver/photometric_fit.h"

namespace fls3d {

// The normal equations' solver of the refinement, each one of Ceres's
// SPARSE_NORMAL_CHOLESKY or CGNR:
// clang-format off
//   kEigenSparseNormalCholesky  "eigen_sparse_normal_cholesky": Eigen's
//                               simplicial LLT, AMD ordering
//   kSparseNormalCholesky       "sparse_normal_cholesky": SuiteSparse's
//                               CHOLMOD (supernodal)
//   kCgnr                       "cgnr": conjugate gradients, Jacobi
//                               preconditioner (inexact steps)
// clang-format on
enum class LinearSolver {
  kEigenSparseNormalCholesky,
  kSparseNormalCholesky,
  kCgnr,
};
// The names above.
const char* ToString(LinearSolver solver);
// False, naming the bad value and the valid ones, for any other name.
bool LinearSolverFromString(const std::string& name, LinearSolver* solver,
                            std::string* error);

struct ElevationSolverOptions {
  // Loss weights (paper defaults, Eq. 15 and 17).
  double beta = 0.3;      // SSIM share of the reconstruction loss, [0, 1]
  double lambda_r = 2.0;  // reconstruction weight, >= 0
  double lambda_s = 1.0;  // smoothness weight, >= 0
  // Scales of the robust losses that approximate L1: quadratic below,
  // linear above.
  double photometric_l1_scale = 0.01;  // [intensity], > 0
  double smoothness_l1_scale = 4e-3;   // [aperture fraction], > 0
  bool use_ssim = true;                // the β term; off = pure L1 data term
  // Warp each pixel once per evaluation (solver/warp_cache.h) instead of in
  // every residual block; off = the plain autodiff functors (same results,
  // slower; kept to measure and to check the cache).
  bool use_warp_cache = true;
  // The SSIM window: true = the nine pixels are warped with the centre's
  // elevation (locally constant elevation, as patch-based stereo assumes
  // fronto-parallel windows), one parameter per residual; false = each pixel
  // with its own elevation, nine parameters per residual (per-term blocks,
  // elevation_objective.h), which multiplies the Cholesky fill. True takes
  // effect with use_warp_cache only (without it, windows have nine).
  bool ssim_constant_elevation_window = true;
  // Photometric compensation: real sonar brightness changes between views
  // (ensonified area and incidence depend on the pose). Each source's warped
  // intensity is scaled by a gain per band of target range rows, Ĩ' = a Ĩ (as
  // direct visual odometry fits affine brightness; the sonar's change is
  // multiplicative), a = Σ I_t / Σ Ĩ over the band at the initial elevations,
  // then held fixed during refinement. Needs use_warp_cache (the cache applies
  // it). With it, the refinement runs in two rounds, refitting the gains at the
  // first round's elevations. Off by default: where brightness is constant it
  // costs accuracy, because pixels warped outside a source's signal bias the
  // band gains (docs/solver_defaults.md has the measurements).
  bool photometric_compensation = false;
  int compensation_bands = 8;  // >= 1 bands of range rows
  // The photometric model (solver/gain_field.h), on by default: a smooth
  // gain field per source (bilinear over range x azimuth nodes), fitted
  // robustly with a weak prior towards 1 at the start elevations of every
  // pyramid level and held fixed in the refinement; at the coarsest level,
  // whose start is the sweep's (biased by the very brightness change), a
  // second round refits it at the first round's elevations (the two rounds
  // share that level's max_iterations). Needs use_warp_cache. Measured in
  // benchmarks/robustness_matrix.cc (docs/photometric_model.md).
  bool photometric_model = true;
  // Rounds of the refinement at a level that starts from a coarser level's
  // map (>= 1, <= 8): they share the level's max_iterations, and the
  // photometric model is refitted at the elevations so far before each
  // round after the first. Each refit at less noisy elevations moves a
  // least-squares beam towards the truth (t_z with beam + gain + speckle:
  // per-triplet median MAE ratio 0.88 for 2 rounds against 1); the beam's
  // instruments (GainFieldOptions::beam_regressor_smoothing_px) do that
  // without the refits, and with them a second round gains nothing, so one
  // round by default (docs/photometric_model.md "Refits at the finer
  // level").
  int finer_level_rounds = 1;
  GainFieldOptions gain_field;
  PhotometricFitOptions fit;  // the self-check's thresholds
  // Speckle smoothing (solver/speckle_filter.h): when the target's relative
  // noise is at least speckle_min_relative_noise, the finest pyramid
  // level's data term sees the target and sources smoothed by a Gaussian of
  // speckle_smoothing_px, and so does the self-check; the coarser levels
  // (whose 2x2 blocks average speckle) see the images as they are. Clean
  // renders measure 0.04-0.07, speckle of 64 to 4 looks 0.13-0.46; on
  // clean images the smoothing would cost accuracy
  // (docs/photometric_model.md, "Speckle").
  double speckle_smoothing_px = 1.0;        // >= 0 [pixels]; 0 = never
  double speckle_min_relative_noise = 0.1;  // >= 0

  // Stages.
  // Coarse-to-fine: with levels > 1 the problem is first solved at half the
  // resolution (recursively), and that solution, upsampled, starts this
  // level instead of the sweep (which then runs at the coarsest level only).
  int pyramid_levels = 2;  // >= 1; 1 = no pyramid
  bool use_sweep = true;   // off: start from initial_elevation_rad
  ElevationSweepOptions sweep;
  double initial_elevation_rad = 0.0;  // start without the sweep [rad]
  bool use_refinement = true;          // off: the sweep's map is the answer

  // Ceres refinement.
  // The normal equations' solver (LinearSolver above). Eigen's is the
  // default by measurement (docs/solver_defaults.md): Debian's CHOLMOD opens
  // an OpenMP parallel region per supernode, whose idle team competes with
  // Ceres's evaluation threads.
  LinearSolver linear_solver = LinearSolver::kEigenSparseNormalCholesky;
  // Iterations per pyramid level, >= 0. The error stops improving long
  // before the cost does, so a few iterations suffice
  // (docs/solver_defaults.md).
  int max_iterations = 5;
  // A level stops early when an iteration lowers the cost by less than this
  // share (> 0). With reweighted steps a level reaches this in 2-4
  // iterations, and the MAE then changes by under 1% (docs/speed.md).
  double function_tolerance = 1e-3;
  // Steps on the robust L1 terms from their reweighted (majorizing) model,
  // robust_l1.h: the same cost, about twice the convergence rate. Off: the
  // Gauss-Newton model of the folded residual, which overshoots. With
  // refine_motion too: its posterior and prior weight linearize the exact
  // form (ElevationObjective::LinearizeExactly).
  bool reweighted_steps = true;
  int num_threads = 2;  // >= 1
  // Optional Ceres context (its thread pool) shared across solves, e.g. one
  // per worker of a labelling pool; not owned. nullptr = Ceres makes one.
  ceres::Context* context = nullptr;
  bool verbose = false;  // Ceres's per-iteration log

  // Motion refinement: each source's source_from_target becomes a Ceres
  // parameter block on SE(3) (motion_block.h), estimated with the elevation
  // map at every pyramid level, under a Gaussian prior centred on the given
  // (navigation) motion with σ per rotation axis [rad] and translation axis
  // [m] (per source overridable, ElevationSource::motion_prior_sigma). Needs
  // use_warp_cache and, with SSIM, ssim_constant_elevation_window.
  bool refine_motion = false;
  double motion_prior_rotation_rad = 0.3 * 3.14159265358979323846 / 180.0;
  double motion_prior_translation_m = 0.005;
  // Multiplies the prior's cost (> 0): the data cost is not a calibrated
  // likelihood, so a unit weight understates the prior against it
  // (docs/motion_refinement.md).
  double motion_prior_weight = 1.0;
  // Also weight each source's prior by its measured data noise, F s², at
  // every pyramid level's start (motion_prior_weight.h), so that the prior
  // and the data are weighed as the likelihoods they stand for.
  bool calibrate_motion_prior = true;
  // With calibrate_motion_prior: before the weight is measured at a level,
  // align the motions alone (the elevation held, the prior at unit weight)
  // for this many Levenberg-Marquardt iterations, so that the pose errors'
  // smooth misfit no longer inflates F s². 0 = measure at the level's start
  // (motion_prior_weight.h).
  int motion_alignment_iterations = 0;
  // True: the aligned motions start the level's refinement; false: they
  // only set the weight, and the level starts from its given motions.
  bool motion_alignment_starts_level = true;
  // Refine the motions at the coarsest pyramid level only; the finer levels
  // hold them at that level's solution (motion_prior_weight.h).
  bool motion_coarsest_level_only = false;

  bool Check(std::string* error) const;
};

struct ElevationSolution {
  Image elevation_rad;  // NaN outside the solved pixels
  Mask solved;          // 1 where φ was estimated
  int num_mask_pixels = 0;
  int num_solved_pixels = 0;
  // Mask pixels no source sees at any elevation (left NaN and reported).
  int num_unseen_pixels = 0;
  // With refine_motion: each source's refined source_from_target and its
  // posterior (motion_posterior.h).
  std::vector<Rigid3d> source_from_target;
  std::vector<SourceMotionPosterior> motion_posterior;
  std::vector<MotionVector> motion_correction;  // ξ(refined, given)
  // With refine_motion: the elevation error the motions' remaining
  // uncertainty implies (motion_block.h): what the navigation, not the
  // images, leaves in the map.
  ElevationErrorFromMotion motion_elevation_error;
};

// What NAME.report.json serializes (our SolveSummary wrapping Ceres's).
struct SolveSummary {
  bool usable = false;      // a solution exists and is finite
  std::string termination;  // Ceres termination type, or the stage that ended
  std::string message;
  double initial_cost = 0.0;  // total cost at the start of the refinement
  double final_cost = 0.0;
  double photometric_cost = 0.0;  // final per-term costs
  double ssim_cost = 0.0;
  double smoothness_cost = 0.0;
  int iterations = 0;
  int num_residual_blocks = 0;
  int num_parameters = 0;
  double pyramid_seconds = 0.0;  // the coarser levels, all stages
  double sweep_seconds = 0.0;
  double setup_seconds = 0.0;
  double refine_seconds = 0.0;
  double jacobian_seconds = 0.0;       // Ceres: residual + Jacobian evaluation
  double linear_solver_seconds = 0.0;  // Ceres: linear solves
  double motion_posterior_seconds = 0.0;  // refine_motion's σ
  double fit_seconds = 0.0;               // the photometric self-check
  double total_seconds = 0.0;
  // Coarser pyramid levels that failed, coarsest first, one line each
  // ("ROWSxCOLS: why"); the level above a failed one starts from the sweep.
  std::vector<std::string> failed_pyramid_levels;
  // The target's relative noise (speckle_filter.h) and the speckle
  // smoothing it chose for the finest level [pixels], 0 = none.
  double relative_noise = 0.0;
  double speckle_smoothing_px = 0.0;
  // How well the photometric model explains the data at the solution.
  PhotometricFit fit;

  std::string BriefReport() const;
};

// With refine_motion the map belongs to the refined motions: each source's
// source_from_target in `data` replaced by the solution's (unchanged when
// the solution has none). What judges or diagnoses the map after the solve
// (the self-check, the diagnosis, the labels) must use them.
void UseRefinedMotions(const ElevationSolution& solution,
                       ElevationProblemData* data);

// The defaults before the photometric model (issue 14), to measure it
// against: ElevationSolverOptions() with the photometric model off.
ElevationSolverOptions PreviousSolverDefaults();

// The speckle smoothing [px] the finest level of a solve of `data` uses
// (speckle_filter.h; 0 = none), and the target's relative noise it rests
// on when `relative_noise` is non-null.
double SpeckleSmoothingPx(const ElevationSolverOptions& options,
                          const ElevationProblemData& data,
                          double* relative_noise);

// The photometric self-check (photometric_fit.h) of `elevation_rad` under
// the photometric model `options` solve with, on the images the finest
// level solved (speckle-smoothed when it was): SolveSummary::fit of a
// solve, and the same for a map read back or solved elsewhere (diagnose,
// filter).
PhotometricFit AssessSolutionFit(const ElevationSolverOptions& options,
                                 const ElevationProblemData& data,
                                 const Image& elevation_rad);

// Solves one frame. Returns false with a message naming the field on bad
// options or data, or when no mask pixel is seen by any source (e.g. the
// sources do not overlap the target).
bool SolveElevation(const ElevationSolverOptions& options,
                    const ElevationProblemData& data,
                    ElevationSolution* solution, SolveSummary* summary,
                    std::string* error);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ELEVATION_SOLVER_H_
