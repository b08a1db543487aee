#include "solver/elevation_diagnosis.h"

#include <ceres/ceres.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "solver/check_error.h"
#include "solver/elevation_objective.h"
#include "solver/photometric_fit.h"
#include "solver/selected_inversion.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

// The share of the bounds' precision that regularizes the posterior.
constexpr double kRegularization = 1e-6;

double Now() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// Median of finite-or-infinite values (NaN excluded); NaN when empty.
double Median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(),
                              [](double v) { return std::isnan(v); }),
               values.end());
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

// The correlation of the photometric residuals e = I_t - Ĩ_s of
// neighbouring solved pixels, along rows (axis 0) and columns (axis 1),
// pooled over the sources, from the cache's current warps.
double ResidualCorrelation(const ElevationProblemData& data,
                           const std::vector<int>& index,
                           const WarpCache& cache, int axis) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  const int di = axis == 0 ? 1 : 0, dj = axis == 0 ? 0 : 1;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, count = 0;
  for (int i = 0; i + di < rows; ++i) {
    for (int j = 0; j + dj < cols; ++j) {
      const int u = index[static_cast<size_t>(i) * cols + j];
      const int v = index[static_cast<size_t>(i + di) * cols + j + dj];
      if (u < 0 || v < 0) continue;
      for (int s = 0; s < cache.num_sources(); ++s) {
        const double a = data.target(i, j) - cache.intensity(cache.Slot(u, s));
        const double b =
            data.target(i + di, j + dj) - cache.intensity(cache.Slot(v, s));
        sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
        count += 1;
      }
    }
  }
  if (count < 2) return 0.0;
  const double va = saa / count - (sa / count) * (sa / count);
  const double vb = sbb / count - (sb / count) * (sb / count);
  if (!(va > 0.0 && vb > 0.0)) return 0.0;
  return (sab / count - (sa / count) * (sb / count)) / std::sqrt(va * vb);
}

}  // namespace

bool DiagnosisOptions::Check(std::string* error) const {
  if (!(observable_sigma_fraction > 0.0 && observable_sigma_fraction <= 1.0)) {
    return Fail(
        error, "observable_sigma_fraction = " + Num(observable_sigma_fraction) +
                   " must be in (0, 1]");
  }
  if (!(degenerate_below >= 0.0 && degenerate_below <= 1.0)) {
    return Fail(error, "degenerate_below = " + Num(degenerate_below) +
                           " must be in [0, 1]");
  }
  if (!(effective_from >= degenerate_below && effective_from <= 1.0)) {
    return Fail(error, "effective_from = " + Num(effective_from) +
                           " must be in [degenerate_below, 1]");
  }
  return true;
}

std::string DiagnosisVerdict(const DiagnosisOptions& options,
                             double observable_fraction) {
  if (observable_fraction < options.degenerate_below) return "degenerate";
  if (observable_fraction < options.effective_from) return "weak";
  return "effective";
}

bool DiagnoseElevation(const DiagnosisOptions& options,
                       const ElevationSolverOptions& solver_options,
                       const ElevationProblemData& data,
                       const Image& elevation_rad,
                       ElevationDiagnosis* diagnosis, std::string* error) {
  const double start = Now();
  *diagnosis = ElevationDiagnosis();
  std::string why;
  if (!options.Check(&why)) return Fail(error, "diagnosis options: " + why);
  if (!solver_options.Check(&why)) {
    return Fail(error, "solver options: " + why);
  }
  if (!data.Check(&why)) return Fail(error, "problem data: " + why);
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  if (elevation_rad.rows() != rows || elevation_rad.cols() != cols) {
    return Fail(error, "elevation is " + std::to_string(elevation_rad.rows()) +
                           "x" + std::to_string(elevation_rad.cols()) +
                           ", the sonar " + std::to_string(rows) + "x" +
                           std::to_string(cols));
  }
  const double bound = sonar.max_elevation_rad();
  const double aperture = 2.0 * bound;
  const size_t n_pixels = static_cast<size_t>(rows) * cols;
  std::vector<int> index(n_pixels, -1);
  std::vector<double> phi;
  for (size_t p = 0; p < n_pixels; ++p) {
    if (!data.mask[p]) continue;
    ++diagnosis->num_pixels;
    const double v = elevation_rad.data()[p];
    if (!std::isfinite(v)) continue;
    index[p] = static_cast<int>(phi.size());
    phi.push_back(std::min(std::max(v, -bound), bound));
  }
  const int n = static_cast<int>(phi.size());
  diagnosis->num_solved_pixels = n;
  if (n == 0) {
    return Fail(error, "no mask pixel has a finite elevation to diagnose");
  }

  // The objective at the point, linearized: data rows first.
  ElevationObjective objective(solver_options, data, index, std::move(phi));
  if (solver_options.photometric_compensation) objective.FitCompensation();
  if (solver_options.photometric_model) {
    std::vector<GainField> gain_fields;  // the solver's model at the point
    FitGainFields(solver_options.gain_field, data, objective.warps(),
                  &objective.cache(), &gain_fields);
  }
  objective.cache().Update();
  ceres::Problem& problem = objective.problem();
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = true;
  evaluate.num_threads = solver_options.num_threads;
  evaluate.residual_blocks = objective.data_blocks();
  int data_rows = 0;
  for (ceres::ResidualBlockId block : evaluate.residual_blocks) {
    data_rows +=
        problem.GetCostFunctionForResidualBlock(block)->num_residuals();
  }
  evaluate.residual_blocks.insert(evaluate.residual_blocks.end(),
                                  objective.smoothness_blocks().begin(),
                                  objective.smoothness_blocks().end());
  for (double& v : objective.phi()) evaluate.parameter_blocks.push_back(&v);
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(evaluate, &cost, &residuals, nullptr, &jacobian)) {
    return Fail(error, "the cost could not be evaluated at the elevations");
  }

  // H_data's diagonal, the non-empty rows and s².
  std::vector<double> data_information(n, 0.0);
  int m = 0;
  double sum_squares = 0.0;
  for (int row = 0; row < jacobian.num_rows; ++row) {
    bool empty = residuals[row] == 0.0;
    for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
      const double j = jacobian.values[k];
      if (j != 0.0) empty = false;
      if (row < data_rows) data_information[jacobian.cols[k]] += j * j;
    }
    if (!empty && row < data_rows) {
      ++m;
      sum_squares += residuals[row] * residuals[row];
    }
  }
  // Neighbouring residuals are correlated (the sonar's resolution cell and
  // texture span pixels, bilinear warps and overlapping SSIM windows share
  // samples), so the m rows carry fewer independent observations than m:
  // the variance of a sum of AR(1)-correlated terms is (1 + ρ) / (1 - ρ)
  // times that of independent ones, per image axis.
  double inflation = 1.0;
  for (int axis = 0; axis < 2; ++axis) {
    const double rho = std::min(
        0.95, std::max(0.0, ResidualCorrelation(data, objective.index(),
                                                objective.cache(), axis)));
    diagnosis->residual_correlation[axis] = rho;
    inflation *= (1.0 + rho) / (1.0 - rho);
  }
  // σ_data (the observability) uses the plain residual variance; the
  // posterior σ, which claims a calibrated error, the inflated one.
  const double s2 = sum_squares / std::max(1, m - n);
  const double s2_posterior = inflation * s2;
  diagnosis->num_residuals = m;
  diagnosis->residual_variance = s2;
  diagnosis->variance_inflation = inflation;
  diagnosis->evaluate_seconds = Now() - start;

  // The data-only σ and the summaries.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  diagnosis->sigma_threshold_rad = options.observable_sigma_fraction * aperture;
  diagnosis->rank_threshold_rad = aperture / std::sqrt(12.0);
  diagnosis->sigma_data_rad = Image(rows, cols, nan);
  diagnosis->sigma_rad = Image(rows, cols, nan);
  std::vector<double> sigma_data(n);
  int observable = 0;
  for (int v = 0; v < n; ++v) {
    sigma_data[v] =
        data_information[v] > 0.0 ? std::sqrt(s2 / data_information[v]) : inf;
    if (sigma_data[v] < diagnosis->sigma_threshold_rad) ++observable;
    if (sigma_data[v] < diagnosis->rank_threshold_rad) {
      ++diagnosis->effective_rank;
    }
  }
  diagnosis->observable_fraction =
      static_cast<double>(observable) / diagnosis->num_pixels;
  diagnosis->verdict =
      DiagnosisVerdict(options, diagnosis->observable_fraction);
  diagnosis->degenerate = diagnosis->verdict == "degenerate";
  diagnosis->median_sigma_data_rad = Median(sigma_data);

  // The posterior σ: diag(H⁻¹) by selected inversion.
  std::vector<double> sigma(n, nan);
  if (options.posterior) {
    const double inversion_start = Now();
    const Eigen::Map<const Eigen::SparseMatrix<double, Eigen::RowMajor>> j(
        jacobian.num_rows, jacobian.num_cols,
        static_cast<Eigen::Index>(jacobian.values.size()), jacobian.rows.data(),
        jacobian.cols.data(), jacobian.values.data());
    // Precision JᵀJ / s² (the data and smoothness), regularized by a
    // vanishing share of the bounds' precision 12 / aperture² so that it
    // can be factorized where nothing constrains the mean elevation.
    Eigen::SparseMatrix<double> identity(n, n);
    identity.setIdentity();
    const Eigen::SparseMatrix<double> jt = j.transpose();
    const Eigen::SparseMatrix<double> h =
        Eigen::SparseMatrix<double>(jt * j) / s2_posterior +
        (kRegularization * 12.0 / (aperture * aperture)) * identity;
    SelectedInversionOptions inversion;
    SelectedInversionResult result;
    if (!InverseDiagonal(h, inversion, &result)) {
      return Fail(error, "posterior covariance: " + result.message);
    }
    // The bounds cap σ: a uniform over ±aperture/2 has σ = aperture / √12.
    for (int v = 0; v < n; ++v) {
      sigma[v] = std::min(std::sqrt(result.diagonal[v]),
                          diagnosis->rank_threshold_rad);
    }
    diagnosis->factor_nonzeros = result.factor_nonzeros;
    diagnosis->inversion_seconds = Now() - inversion_start;
    diagnosis->median_sigma_rad = Median(sigma);
  } else {
    diagnosis->median_sigma_rad = nan;
  }
  for (size_t p = 0; p < n_pixels; ++p) {
    const int v = index[p];
    if (v < 0) continue;
    diagnosis->sigma_data_rad.data()[p] = static_cast<float>(sigma_data[v]);
    diagnosis->sigma_rad.data()[p] = static_cast<float>(sigma[v]);
  }
  diagnosis->total_seconds = Now() - start;
  return true;
}

}  // namespace fls3d
