#include "solver/elevation_diagnosis.h"

#include <ceres/ceres.h>

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "solver/check_error.h"
#include "solver/elevation_objective.h"
#include "solver/residual_noise.h"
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

// The Jacobian of the smoothness rows at φ = 0 (every difference zero),
// each block's cost function evaluated directly (Problem::Evaluate would
// also refresh the warp cache, a full warp of the frame, for nothing) with
// its loss's ρ'(0) applied as Ceres's corrector does; no rows when there is
// no smoothness term.
bool SmoothnessAtZero(ElevationObjective* objective,
                      Eigen::SparseMatrix<double>* jacobian) {
  ceres::Problem& problem = objective->problem();
  const double* base = objective->phi().data();
  std::vector<Eigen::Triplet<double>> entries;
  int rows = 0;
  for (ceres::ResidualBlockId block : objective->smoothness_blocks()) {
    const ceres::CostFunction* cost =
        problem.GetCostFunctionForResidualBlock(block);
    const ceres::LossFunction* loss =
        problem.GetLossFunctionForResidualBlock(block);
    std::vector<double*> blocks;
    problem.GetParameterBlocksForResidualBlock(block, &blocks);
    const int k = static_cast<int>(blocks.size());
    const int m = cost->num_residuals();
    const std::vector<double> zero(k, 0.0);
    std::vector<const double*> parameters(k);
    std::vector<double> residuals(m), values(static_cast<size_t>(m) * k);
    std::vector<double*> jacobians(k);
    for (int i = 0; i < k; ++i) {
      parameters[i] = &zero[i];
      jacobians[i] = values.data() + static_cast<size_t>(i) * m;
    }
    if (!cost->Evaluate(parameters.data(), residuals.data(),
                        jacobians.data())) {
      return false;
    }
    double corrector = 1.0;
    if (loss != nullptr) {
      double rho[3];
      loss->Evaluate(0.0, rho);
      corrector = std::sqrt(rho[1]);
    }
    for (int r = 0; r < m; ++r) {
      for (int i = 0; i < k; ++i) {
        const double v = jacobians[i][r] * corrector;
        if (v != 0.0) {
          entries.emplace_back(rows + r, static_cast<int>(blocks[i] - base), v);
        }
      }
    }
    rows += m;
  }
  *jacobian = Eigen::SparseMatrix<double>(
      rows, static_cast<int>(objective->phi().size()));
  jacobian->setFromTriplets(entries.begin(), entries.end());
  return true;
}

// σ of every unknown: the Laplace approximation of the posterior whose
// likelihood is the measured noise (residual_noise.h) and whose prior is the
// solver's smoothness, corrected for correlated residuals and bounded by
// the aperture (elevation_diagnosis.h says why each step).
bool PosteriorSigma(const Eigen::SparseMatrix<double>& smoothness,
                    double smoothness_weight, double smoothness_scale,
                    const std::vector<double>& cost_information,
                    const std::vector<double>& sigma_data,
                    const ResidualNoise& noise, const std::vector<double>& phi,
                    double bound, ElevationDiagnosis* diagnosis,
                    std::vector<double>* sigma, std::string* error) {
  const int n = static_cast<int>(phi.size());
  // The cost's temperature T: the cost / T is the log-posterior whose data
  // curvature equals the noise's Fisher information, in total.
  double cost_total = 0.0, fisher_total = 0.0;
  for (int v = 0; v < n; ++v) {
    cost_total += cost_information[v];
    fisher_total += noise.information[v];
  }
  const double temperature =
      cost_total > 0.0 && fisher_total > 0.0 ? cost_total / fisher_total : 1.0;
  diagnosis->posterior_temperature = temperature;
  // The smoothness λ_s |r| (r = k Δφ) is a Laplace prior exp(−λ_s k |Δφ| /
  // T) on each neighbour difference. Its soft-L1 curvature at the mode,
  // λ_s k² / a (a its scale), is an artefact of the smoothing (2T / (λ_s a)
  // times that of the next choice, and unbounded as a → 0); the Gaussian of
  // the prior's own variance 2 T² / (λ_s k)² stands for it. The rows taken
  // at Δφ = 0 are k √(λ_s / a), hence the factor λ_s a / (2 T²).
  Eigen::SparseMatrix<double> h(n, n);
  if (smoothness.rows() > 0) {
    const Eigen::SparseMatrix<double> st = smoothness.transpose();
    h = Eigen::SparseMatrix<double>(st * smoothness) *
        (smoothness_weight * smoothness_scale /
         (2.0 * temperature * temperature));
  }
  // The data's information, plus a vanishing share of the bounds'
  // precision 12 / aperture² so that H factorizes where nothing constrains
  // the mean elevation.
  // Only an observable pixel (σ_data below the threshold: the verdict's
  // own test) lends information: the Laplace approximation takes its cost
  // as quadratic over ±2σ, which for a weakly informed pixel spans most of
  // the aperture, where the warped texture no longer resembles its
  // linearization. Pooled, such pixels (all of a degenerate motion's)
  // claimed a certainty their cost profile does not have. In a frame the
  // verdict calls degenerate no pixel lends any: its few "observable"
  // pixels (under 2%, chance texture matches) would otherwise anchor the
  // whole smooth field (measured: σ 0.016 rad against errors of 0.07 on a
  // 512x128 t_x triplet with 9 such pixels).
  const double aperture = 2.0 * bound;
  const double regularization = kRegularization * 12.0 / (aperture * aperture);
  const double min_information =
      1.0 / (diagnosis->sigma_threshold_rad * diagnosis->sigma_threshold_rad);
  std::vector<double> information(n, 0.0);
  double informed_total = 0.0;
  for (int v = 0; v < n; ++v) {
    if (!diagnosis->degenerate &&
        sigma_data[v] < diagnosis->sigma_threshold_rad) {
      information[v] = noise.information[v];
    }
    informed_total += information[v];
    h.coeffRef(v, v) += information[v] + regularization;
  }
  SelectedInversionOptions inversion;
  SelectedInversionResult result;
  if (!InverseDiagonal(h, inversion, &result)) {
    return Fail(error, "posterior covariance: " + result.message);
  }
  diagnosis->factor_nonzeros = result.factor_nonzeros;
  const double mean_information = informed_total / n;
  for (int v = 0; v < n; ++v) {
    // H⁻¹ pools the information of N pixels as if their scores were
    // independent; correlated ones give F(N) times the variance, and
    // pooling never leaves a pixel less certain than its own data would.
    // A pixel without data of its own pools N typical pixels' worth.
    const double pooled = result.diagonal[v];
    const double own = information[v];
    const double num_pooled =
        own > 0.0
            ? 1.0 / (own * pooled)
            : 1.0 / (std::max(mean_information, min_information) * pooled);
    double variance = PoolingInflation(noise, num_pooled) * pooled;
    if (own > 0.0) variance = std::min(variance, 1.0 / own);
    (*sigma)[v] = std::sqrt(BoundedMeanSquare(phi[v], variance, -bound, bound));
  }
  return true;
}

}  // namespace

double BoundedMeanSquare(double estimate, double variance, double lo,
                         double hi) {
  const double width = hi - lo;
  if (!(variance < 400.0 * width * width)) {
    const double a = estimate - lo, b = hi - estimate;
    return (a * a * a + b * b * b) / (3.0 * width);
  }
  const double sd = std::sqrt(variance);
  const double alpha = (lo - estimate) / sd, beta = (hi - estimate) / sd;
  auto density = [](double x) {
    return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
  };
  auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); };
  const double z = cdf(beta) - cdf(alpha);
  return variance * (1.0 + (alpha * density(alpha) - beta * density(beta)) / z);
}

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
  // σ_data (the observability) uses the cost's own residual variance.
  const double s2 = sum_squares / std::max(1, m - n);
  diagnosis->num_residuals = m;
  diagnosis->residual_variance = s2;
  // The posterior's likelihood: the photometric noise measured at the point.
  // (Only the posterior needs it: `filter` and the diagnosis at the truth
  // skip its cost.)
  ResidualNoise noise;
  if (options.posterior) {
    MeasureResidualNoise(data, objective.index(), objective.phi(),
                         objective.cache(), &noise);
  }
  diagnosis->noise_scale = noise.scale;
  for (int axis = 0; axis < 2; ++axis) {
    diagnosis->residual_correlation[axis] = noise.correlation[axis];
  }
  diagnosis->score_inflation = noise.score_inflation;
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

  // The posterior σ (the header's Laplace approximation).
  std::vector<double> sigma(n, nan);
  diagnosis->median_sigma_rad = nan;
  if (options.posterior) {
    const double inversion_start = Now();
    Eigen::SparseMatrix<double> smoothness_at_zero;
    if (!SmoothnessAtZero(&objective, &smoothness_at_zero)) {
      return Fail(error, "the smoothness could not be evaluated");
    }
    if (!PosteriorSigma(smoothness_at_zero, solver_options.lambda_s,
                        solver_options.smoothness_l1_scale, data_information,
                        sigma_data, noise, objective.phi(), bound, diagnosis,
                        &sigma, error)) {
      return false;
    }
    diagnosis->inversion_seconds = Now() - inversion_start;
    diagnosis->median_sigma_rad = Median(sigma);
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
