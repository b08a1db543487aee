// Observability diagnostics of one frame's elevation problem: how well the
// data determine each pixel's elevation, from the problem's own curvature
// (the paper's central finding is that some motions cannot reveal φ at all).
//
// At a given elevation map (the solution, or the ground truth) the frame's
// objective (elevation_objective.h, the solver's cost) is linearized: J, the
// Jacobian of every residual in φ, with the robust L1 folded in (at large
// residuals the L1 gives less curvature than a square would).
//   - Data information: H_data = J_dᵀ J_d over the photometric and SSIM rows
//     only, no smoothness prior. With constant-elevation SSIM windows (the
//     default) each data row depends on one pixel's φ, so H_data is diagonal
//     and its entries are its eigenvalues; with 9-parameter windows its
//     diagonal is used. σ_data = sqrt(s² / H_data,pp) [rad], +inf where the
//     data give no information.
//   - Posterior: the precision H = Jᵀ J / s² over all rows (data and the
//     smoothness of Eq. 16), σ = sqrt([H⁻¹]_pp) by selected inversion
//     (selected_inversion.h) of the diagonal, not a dense inverse and not
//     ceres::Covariance (minutes at 65k parameters). The bounds cap σ at
//     aperture / √12, the σ of a uniform over ±aperture/2; they are not a
//     per-pixel Gaussian prior, which the smoothness would pool into a
//     false certainty about the mean elevation of a degenerate frame (only
//     a 1e-6 share of that precision regularizes H for its factorization).
//   - Scale: s² = F Σ r² / (m - n) over the m non-empty data rows and n
//     unknowns (the residual variance at the point: the cost is not a
//     calibrated likelihood, and the Gauss-Newton covariance (JᵀJ)⁻¹ assumes
//     unit-variance residuals; the smoothness rows are a prior, not
//     observations). σ_data uses s² itself. The posterior σ, which claims
//     to bound the actual error, uses F s²: F corrects for correlated
//     residuals: neighbouring
//     pixels share the sonar's resolution cell, the texture, bilinear
//     samples and overlapping SSIM windows, so m rows hold fewer independent
//     observations; with ρ_r, ρ_c the correlation of neighbouring
//     photometric residuals along rows and columns (clamped to [0, 0.95]),
//     F = Π (1 + ρ) / (1 - ρ), the variance inflation of a sum of AR(1)
//     terms. Measured on two 512x128 noise-free ω_x triplets: without F
//     (and with the smoothness rows in s²) 62% of pixels had their actual
//     error within 2σ; with it 98.7% and 97.1%. Where the residuals are
//     structured rather than noisy (t_z's brightness change between views),
//     F makes σ conservative (80.7% and 99.9% on two t_z triplets), as on
//     noise-free images, whose residuals are smooth model error (ρ at the
//     0.95 clamp: F = 1521, 100% within 2σ).
// Summaries:
//   - effective_rank: the count of eigenvalues of H_data (pixels) above
//     12 / aperture², i.e. pixels for which the data alone say more than
//     the bounds (σ_data < aperture / √12), out of num_solved_pixels.
//   - observable_fraction: the share of mask pixels (unsolved ones count as
//     unobservable) with σ_data < observable_sigma_fraction × aperture,
//     default aperture / 5 (2.8° for a 14° aperture). One pixel's data terms
//     alone pin φ only coarsely (the smoothness pools them), so the question
//     is whether the data carry elevation information at all. Measured
//     (512x128 test triplets, the recipes' noise, two per motion): t_x, t_y,
//     ω_z and ω_y at the recipes' magnitudes 0.000 (σ_data > aperture / 2
//     at 99.8% of pixels or more); ω_x 0.59-0.65; t_z 0.53-0.63.
//   - verdict: "degenerate" below degenerate_below (0.02), "effective" from
//     effective_from (0.25), "weak" between; degenerate = the first.
#ifndef FLS3D_SOLVER_ELEVATION_DIAGNOSIS_H_
#define FLS3D_SOLVER_ELEVATION_DIAGNOSIS_H_

#include <cstdint>
#include <string>

#include "solver/elevation_problem.h"
#include "solver/elevation_solver.h"
#include "solver/image.h"

namespace fls3d {

struct DiagnosisOptions {
  // A pixel is observable when σ_data < this × aperture; in (0, 1].
  double observable_sigma_fraction = 0.2;
  // Verdicts on observable_fraction: "degenerate" below degenerate_below,
  // "weak" below effective_from, else "effective"; 0 <= degenerate_below
  // <= effective_from <= 1.
  double degenerate_below = 0.02;
  double effective_from = 0.25;
  // Also the posterior σ of the full problem (selected inversion); off =
  // σ_data only (the fast screening of `fls3d filter`).
  bool posterior = true;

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
  std::string verdict;  // "degenerate", "weak" or "effective"
  // The thresholds used [rad] and the scale.
  double sigma_threshold_rad = 0.0;  // observable below this σ_data
  double rank_threshold_rad = 0.0;   // aperture / √12
  double residual_variance = 0.0;    // s²
  int num_residuals = 0;             // m
  // Correlation of neighbouring photometric residuals along rows and
  // columns, and the variance inflation F they give the posterior's s².
  double residual_correlation[2] = {0.0, 0.0};
  double variance_inflation = 1.0;
  double median_sigma_data_rad = 0.0;  // over solved pixels (inf counts)
  double median_sigma_rad = 0.0;
  int64_t factor_nonzeros = 0;  // of the posterior's Cholesky factor
  double evaluate_seconds = 0.0;
  double inversion_seconds = 0.0;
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

// "degenerate", "weak" or "effective" for an observable fraction.
std::string DiagnosisVerdict(const DiagnosisOptions& options,
                             double observable_fraction);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ELEVATION_DIAGNOSIS_H_
