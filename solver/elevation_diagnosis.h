// Observability diagnostics of one frame's elevation problem: how well the
// data determine each pixel's elevation, from the problem's own curvature
// (the paper's central finding is that some motions cannot reveal φ at all).
//
// At a given elevation map (the solution, or the ground truth) the frame's
// objective (elevation_objective.h, the solver's cost) is linearized: J, the
// Jacobian of every residual in φ, with the robust L1 folded in (at large
// residuals the L1 gives less curvature than a square would).
//   - Data information (the observability): H_data = J_dᵀ J_d over the
//     photometric and SSIM rows only, no smoothness prior. With
//     constant-elevation SSIM windows (the default) each data row depends on
//     one pixel's φ, so H_data is diagonal and its entries are its eigenvalues;
//     with 9-parameter windows its diagonal is used. σ_data = sqrt(s² /
//     H_data,pp) [rad], +inf where the data give no information.
//   - Scale of σ_data: s² = Σ r² / (m - n) over the m observed data rows
//     (ElevationObjective::data_row_observed: a source that sees the pixel)
//     and n unknowns (the cost's residual variance at the point).
//   - Posterior σ: the predicted RMS error of the estimate, from a Laplace
//     approximation whose likelihood is measured (docs/sigma.md has the
//     validation). The noise (residual_noise.h): a robust σ_s per source
//     from the photometric residuals, the Fisher information D_p = Σ_s
//     g_s² / σ_s² of each pixel, and the pooled variance's inflation F(B)
//     for blocks of B x B pixels. The prior is the solver's smoothness at
//     the cost's temperature T = Σ_p c_p / Σ_p D_p (c_p the data cost's
//     Gauss-Newton curvature), so that the solver's own balance of data
//     and smoothness is kept and only its scale comes from the noise:
//       H = diag(D) + J_sᵀ J_s / T (+ 1e-6 × 12 / aperture², so that it
//       factorizes where nothing constrains the mean elevation);
//     v_p = [H⁻¹]_pp by selected inversion (selected_inversion.h, not a
//     dense inverse and not ceres::Covariance: minutes at 65k parameters).
//     v_p pools N_p = 1 / (D_p v_p) pixels' information as if they were
//     independent; with correlated scores it is worth F(√N_p) times less
//     (and pooling never leaves a pixel less certain than its own data:
//     v_p ≤ 1 / D_p).
//     The scales' discrepancy (scale_discrepancy): the noise is not the
//     only error. The solver's optimum is off by a smooth model error that
//     both sources share (the renderer integrates each range cell over the
//     elevation aperture, the warp takes one elevation per pixel), which no
//     statistic of the residuals at φ̂ reveals (docs/sigma.md). The same
//     cost on the problem halved (elevation_pyramid.h: 2x2 means, the
//     coarser resolution cells) sees a different model error; its optimum
//     near φ̂ (started from φ̂'s 2x2 means, a Gauss-Newton step), upsampled,
//     differs from φ̂ by d_p, and the variance gains d_p² (the mean square
//     error = variance + model error², with d_p the model error's size at
//     that pixel as the frame itself measures it).
//     The bounds then enter as a uniform prior (BoundedMeanSquare): where
//     the data cannot tell, σ is the RMS distance from φ̂ to a point
//     uniform in the aperture, up to aperture / √3 at a bound.
//     Why not s² F (JᵀJ)⁻¹ capped at aperture / √12: s² from the mean
//     square of all rows counts model mismatch (shadows, occlusion edges)
//     as noise everywhere, and an AR(1) F from one-pixel correlations
//     inflates each pixel's own data, whose error does not depend on
//     neighbours, while the long-range correlation of a degenerate motion's
//     model error goes unseen (a false, pooled certainty;
//     docs/solver_defaults.md).
// Summaries:
//   - effective_rank: the count of eigenvalues of H_data (pixels) above
//     12 / aperture², i.e. pixels for which the data alone say more than
//     the bounds (σ_data < aperture / √12), out of num_solved_pixels.
//   - observable_fraction: the share of mask pixels (unsolved ones count as
//     unobservable) with σ_data < observable_sigma_fraction × aperture,
//     default aperture / 5 (2.8° for a 14° aperture). One pixel's data terms
//     alone pin φ only coarsely (the smoothness pools them), so the question
//     is whether the data carry elevation information at all
//     (docs/solver_defaults.md has the fractions per motion).
//   - verdict (frame_verdict.h): degenerate below degenerate_below,
//     effective from effective_from, weak between; degenerate = the first.
#ifndef FLS3D_SOLVER_ELEVATION_DIAGNOSIS_H_
#define FLS3D_SOLVER_ELEVATION_DIAGNOSIS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "solver/elevation_problem.h"
#include "solver/elevation_solver.h"
#include "solver/frame_verdict.h"
#include "solver/image.h"

namespace fls3d {

class ElevationObjective;

struct DiagnosisOptions {
  // A pixel is observable when σ_data < this × aperture; in (0, 1].
  double observable_sigma_fraction = 0.2;
  // Verdicts on observable_fraction: degenerate below degenerate_below,
  // weak below effective_from, else effective; 0 <= degenerate_below
  // <= effective_from <= 1.
  double degenerate_below = 0.02;
  double effective_from = 0.25;
  // Also the posterior σ of the full problem (selected inversion); off =
  // σ_data only (the fast screening of `fls3d filter`).
  bool posterior = true;
  // The posterior σ also counts the model error the two scales of the
  // solver's pyramid disagree by (the header's "scales' discrepancy"); off
  // = the Laplace approximation alone. The coarse level takes
  // scale_discrepancy_iterations >= 0 Gauss-Newton steps from φ̂ (0
  // measures nothing: d is then φ̂ minus its own 2x2 means). On by
  // default: errors within 2σ 0.80-1.00 on the effective frames of
  // docs/sigma.md's sets (0.65-0.98 without), for 11% more instructions
  // per diagnosis; one step calibrates as two did (docs/sigma.md).
  bool scale_discrepancy = true;
  int scale_discrepancy_iterations = 1;

  bool Check(std::string* error) const;
};

struct ElevationDiagnosis {
  Image sigma_rad;       // posterior σ(φ); NaN where not solved
  Image sigma_data_rad;  // data-only σ(φ); +inf: no information; NaN: not
                         // solved
  int num_pixels = 0;    // mask pixels
  int num_solved_pixels = 0;  // mask pixels with a finite elevation
  int effective_rank = 0;
  double observable_fraction = 0.0;
  bool degenerate = true;
  // Degenerate, weak or effective (kUnexplained only from VerdictWithFit).
  FrameVerdict verdict = FrameVerdict::kDegenerate;
  // The thresholds used [rad] and the scale.
  double sigma_threshold_rad = 0.0;  // observable below this σ_data
  double rank_threshold_rad = 0.0;   // aperture / √12
  double residual_variance = 0.0;    // s²
  int num_residuals = 0;             // m
  // The posterior's noise model (residual_noise.h): the robust σ of each
  // source's photometric residuals [intensity], the correlation of
  // neighbouring residuals along rows and columns, the pooled variance's
  // inflation F for blocks of 1, 2, 4, ... pixels a side, and the cost's
  // temperature T (cost / T = log-posterior).
  std::vector<double> noise_scale;
  double residual_correlation[2] = {0.0, 0.0};
  std::vector<double> score_inflation;
  double posterior_temperature = 0.0;
  double median_sigma_data_rad = 0.0;  // over solved pixels (inf counts)
  double median_sigma_rad = 0.0;
  // The scales' discrepancy d [rad] (NaN where not solved; empty when not
  // computed: off, no posterior, or a degenerate frame).
  Image scale_discrepancy_rad;
  int64_t factor_nonzeros = 0;  // of the posterior's Cholesky factor
  double evaluate_seconds = 0.0;
  double inversion_seconds = 0.0;
  double scale_discrepancy_seconds = 0.0;
  double total_seconds = 0.0;
};

// Diagnoses the problem of `data` (with the solver's cost, `solver_options`)
// at the elevations `elevation_rad` (rows x cols; NaN = not solved; values
// are clamped to the bounds). Returns false with a message naming the field
// on bad options or data, when no mask pixel has a finite elevation, or
// when the posterior's factorization fails.
bool DiagnoseElevation(const DiagnosisOptions& options,
                       const ElevationSolverOptions& solver_options,
                       const ElevationProblemData& data,
                       const Image& elevation_rad,
                       ElevationDiagnosis* diagnosis, std::string* error);

// Where the photometric model does not explain the frame (the verdict
// kUnexplained of VerdictWithFit, photometric_fit.h) the Laplace
// approximation of its likelihood is no posterior: the data are taken to
// say nothing, as on a degenerate frame, and σ becomes the bounds' prior,
// the RMS distance from φ̂ (`elevation_rad`) to a point uniform in the
// aperture (measured: σ from the data claimed 0.006-0.018 rad where the
// error was 0.02-0.04 on such frames, docs/sigma.md). Leaves unsolved
// pixels NaN.
void DiscardDataInformation(const Image& elevation_rad, double bound_rad,
                            ElevationDiagnosis* diagnosis);

// The one rule for a frame's photometric fit, for every caller (diagnose,
// label, Python): the verdict becomes VerdictWithFit's, and a frame the
// model does not explain gets the bounds' prior as its σ
// (DiscardDataInformation; when σ was computed).
void ApplyPhotometricFit(const PhotometricFit& fit, const Image& elevation_rad,
                         double bound_rad, ElevationDiagnosis* diagnosis);

// The options for a frame whose photometric fit is known before its
// diagnosis: no scales' discrepancy where the fit is poor, since such a
// frame is degenerate (none is computed) or unexplained (ApplyPhotometricFit
// replaces σ by the bounds' prior), so σ is the same without its cost.
DiagnosisOptions OptionsForFit(const DiagnosisOptions& options,
                               const PhotometricFit& fit);

// One Gauss-Newton step of `objective`'s cost in the elevations (the
// motions fixed), clamped to the bounds ±bound: the step of Ceres's first
// Levenberg-Marquardt iteration from its initial trust region (the
// diagonal damped by 1e-4 of itself), without what a solve adds around it
// for one step (its preprocessing, a cost evaluation at the candidate, the
// Jacobian at the new point for a next iteration: 40% of the scales'
// discrepancy's instructions). The scales' discrepancy takes its coarse
// steps with it. False, with the elevations unchanged, when a block cannot
// be evaluated or the system does not factorize. `objective` holds its
// blocks as terms (ElevationObjective::Holding::kTermsOnly).
bool GaussNewtonStep(double bound, ElevationObjective* objective);

// E[(φ − φ̂)²] for φ ~ N(φ̂, v) truncated to [lo, hi], the bounds taken as
// a uniform prior: v (1 + (α ϕ(α) − β ϕ(β)) / Z), α = (lo − φ̂) / √v,
// β = (hi − φ̂) / √v, Z = Φ(β) − Φ(α). It is v where the bounds are far,
// and the uniform's mean square about φ̂, ((φ̂ − lo)³ + (hi − φ̂)³) /
// (3 (hi − lo)), where √v dwarfs them: an estimate at a bound may then be
// off by the whole aperture, and σ says so (up to aperture / √3).
// lo <= estimate <= hi, variance > 0.
double BoundedMeanSquare(double estimate, double variance, double lo,
                         double hi);

// Degenerate, weak or effective for an observable fraction.
FrameVerdict DiagnosisVerdict(const DiagnosisOptions& options,
                              double observable_fraction);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ELEVATION_DIAGNOSIS_H_
