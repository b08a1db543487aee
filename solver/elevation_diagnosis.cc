#include "solver/elevation_diagnosis.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "solver/elevation_objective.h"
#include "solver/elevation_pyramid.h"
#include "solver/gain_field.h"
#include "solver/photometric_fit.h"
#include "solver/residual_noise.h"
#include "solver/selected_inversion.h"
#include "solver/unknown_index.h"
#include "util/check_error.h"
#include "util/statistics.h"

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

// The Jacobian of the smoothness rows at φ = 0 (every difference zero),
// each term's cost function evaluated at zero (the warp cache is not
// needed) with its loss's ρ'(0) applied as Ceres's corrector does; no rows
// when there is no smoothness term. `objective` holds terms only.
bool SmoothnessAtZero(ElevationObjective* objective,
                      Eigen::SparseMatrix<double>* jacobian) {
  CHECK(objective->holding() == ElevationObjective::Holding::kTermsOnly);
  const double* base = objective->phi().data();
  std::vector<Eigen::Triplet<double>> entries;
  int rows = 0;
  // Buffers reused across the blocks (one per pixel).
  std::vector<double*> jacobians;
  std::vector<const double*> parameters;
  std::vector<double> zero, residuals, values;
  for (int t = 0; t < objective->num_smoothness_terms(); ++t) {
    const ElevationObjective::Term term = objective->smoothness_term(t);
    const ceres::CostFunction* cost = term.cost;
    const ceres::LossFunction* loss = term.loss;
    double* const* blocks = term.parameters;
    const int k = term.num_parameters;
    const int m = cost->num_residuals();
    zero.assign(k, 0.0);
    parameters.resize(k);
    residuals.resize(m);
    values.resize(static_cast<size_t>(m) * k);
    jacobians.resize(k);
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

// The cost's temperature T: the cost / T is the log-posterior whose data
// curvature equals the noise's Fisher information, in total.
double PosteriorTemperature(const std::vector<double>& cost_information,
                            const ResidualNoise& noise) {
  double cost_total = 0.0, fisher_total = 0.0;
  for (size_t v = 0; v < cost_information.size(); ++v) {
    cost_total += cost_information[v];
    fisher_total += noise.information[v];
  }
  return cost_total > 0.0 && fisher_total > 0.0 ? cost_total / fisher_total
                                                : 1.0;
}

// The smoothness prior's precision. The smoothness λ_s |r| (r = k Δφ) is a
// Laplace prior exp(−λ_s k |Δφ| / T) on each neighbour difference. Its
// soft-L1 curvature at the mode, λ_s k² / a (a its scale), is an artefact
// of the smoothing (2T / (λ_s a) times that of the next choice, and
// unbounded as a → 0); the Gaussian of the prior's own variance
// 2 T² / (λ_s k)² stands for it. The rows taken at Δφ = 0 are
// k √(λ_s / a), hence the factor λ_s a / (2 T²).
Eigen::SparseMatrix<double> SmoothnessPrecision(
    const Eigen::SparseMatrix<double>& smoothness, double smoothness_weight,
    double smoothness_scale, double temperature, int n) {
  Eigen::SparseMatrix<double> h(n, n);
  if (smoothness.rows() > 0) {
    const Eigen::SparseMatrix<double> st = smoothness.transpose();
    h = Eigen::SparseMatrix<double>(st * smoothness) *
        (smoothness_weight * smoothness_scale /
         (2.0 * temperature * temperature));
  }
  return h;
}

// The information each unknown lends the posterior. Only an observable
// pixel (σ_data below the threshold: the verdict's own test) lends any:
// the Laplace approximation takes its cost as quadratic over ±2σ, which for
// a weakly informed pixel spans most of the aperture, where the warped
// texture no longer resembles its linearization. Pooled, such pixels (all
// of a degenerate motion's) claimed a certainty their cost profile does not
// have. In a frame the verdict calls degenerate no pixel lends any: its few
// "observable" pixels (chance texture matches) would otherwise anchor the
// whole smooth field (docs/solver_defaults.md).
std::vector<double> LentInformation(const std::vector<double>& sigma_data,
                                    const ResidualNoise& noise,
                                    const ElevationDiagnosis& diagnosis) {
  std::vector<double> information(sigma_data.size(), 0.0);
  for (size_t v = 0; v < sigma_data.size(); ++v) {
    if (!diagnosis.degenerate &&
        sigma_data[v] < diagnosis.sigma_threshold_rad) {
      information[v] = noise.information[v];
    }
  }
  return information;
}

// σ of every unknown: the Laplace approximation of the posterior whose
// likelihood is the measured noise (residual_noise.h) and whose prior is the
// solver's smoothness, corrected for correlated residuals and bounded by
// the aperture (elevation_diagnosis.h says why each step).
bool PosteriorSigma(const Eigen::SparseMatrix<double>& smoothness,
                    double smoothness_weight, double smoothness_scale,
                    const std::vector<double>& cost_information,
                    const std::vector<double>& sigma_data,
                    const ResidualNoise& noise,
                    const std::vector<double>& discrepancy,
                    const std::vector<double>& phi, double bound,
                    ElevationDiagnosis* diagnosis, std::vector<double>* sigma,
                    std::string* error) {
  const int n = static_cast<int>(phi.size());
  const double temperature = PosteriorTemperature(cost_information, noise);
  diagnosis->posterior_temperature = temperature;
  Eigen::SparseMatrix<double> h = SmoothnessPrecision(
      smoothness, smoothness_weight, smoothness_scale, temperature, n);
  // The data's information, plus a vanishing share of the bounds'
  // precision 12 / aperture² so that H factorizes where nothing constrains
  // the mean elevation.
  const double aperture = 2.0 * bound;
  const double regularization = kRegularization * 12.0 / (aperture * aperture);
  const std::vector<double> information =
      LentInformation(sigma_data, noise, *diagnosis);
  double informed_total = 0.0;
  for (int v = 0; v < n; ++v) {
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
  const double min_information =
      1.0 / (diagnosis->sigma_threshold_rad * diagnosis->sigma_threshold_rad);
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
    // The model error the two scales disagree by, on top of the noise's.
    if (!discrepancy.empty()) variance += discrepancy[v] * discrepancy[v];
    (*sigma)[v] = std::sqrt(BoundedMeanSquare(phi[v], variance, -bound, bound));
  }
  return true;
}

// Per-unknown values into an image (NaN where not solved).
Image ToImage(const UnknownIndex& index, const std::vector<double>& values) {
  Image image(index.rows(), index.cols(),
              std::numeric_limits<float>::quiet_NaN());
  for (int v = 0; v < index.num_unknowns(); ++v) {
    image.data()[index.pixel(v)] = static_cast<float>(values[v]);
  }
  return image;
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

void DiscardDataInformation(const Image& elevation_rad, double bound_rad,
                            ElevationDiagnosis* diagnosis) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> sigma;
  for (size_t p = 0; p < diagnosis->sigma_rad.size(); ++p) {
    float& s = diagnosis->sigma_rad.data()[p];
    if (std::isnan(s)) continue;
    const double phi =
        std::clamp<double>(elevation_rad.data()[p], -bound_rad, bound_rad);
    s = static_cast<float>(
        std::sqrt(BoundedMeanSquare(phi, inf, -bound_rad, bound_rad)));
    sigma.push_back(s);
  }
  diagnosis->median_sigma_rad = MedianWithoutNaN(sigma);
}

void ApplyPhotometricFit(const PhotometricFit& fit, const Image& elevation_rad,
                         double bound_rad, ElevationDiagnosis* diagnosis) {
  diagnosis->verdict = VerdictWithFit(diagnosis->verdict, fit);
  if (diagnosis->verdict == FrameVerdict::kUnexplained &&
      !diagnosis->sigma_rad.empty()) {
    DiscardDataInformation(elevation_rad, bound_rad, diagnosis);
  }
}

DiagnosisOptions OptionsForFit(const DiagnosisOptions& options,
                               const PhotometricFit& fit) {
  DiagnosisOptions for_fit = options;
  if (fit.poor) for_fit.scale_discrepancy = false;
  return for_fit;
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
  if (scale_discrepancy_iterations < 0) {
    return Fail(error, "scale_discrepancy_iterations = " +
                           std::to_string(scale_discrepancy_iterations) +
                           " must be >= 0");
  }
  return true;
}

FrameVerdict DiagnosisVerdict(const DiagnosisOptions& options,
                              double observable_fraction) {
  if (observable_fraction < options.degenerate_below) {
    return FrameVerdict::kDegenerate;
  }
  if (observable_fraction < options.effective_from) return FrameVerdict::kWeak;
  return FrameVerdict::kEffective;
}

namespace {

bool CheckDiagnosisInputs(const DiagnosisOptions& options,
                          const ElevationSolverOptions& solver_options,
                          const ElevationProblemData& data,
                          const Image& elevation_rad, std::string* error) {
  std::string why;
  if (!options.Check(&why)) return Fail(error, "diagnosis options: " + why);
  if (!solver_options.Check(&why)) {
    return Fail(error, "solver options: " + why);
  }
  if (!data.Check(&why)) return Fail(error, "problem data: " + why);
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  if (elevation_rad.rows() != rows || elevation_rad.cols() != cols) {
    return Fail(error, "elevation is " + std::to_string(elevation_rad.rows()) +
                           "x" + std::to_string(elevation_rad.cols()) +
                           ", the sonar " + std::to_string(rows) + "x" +
                           std::to_string(cols));
  }
  return true;
}

// The unknowns: the mask pixels with a finite elevation, clamped to the
// bounds. Counts the mask's pixels into `diagnosis`.
void UnknownsAt(const ElevationProblemData& data, const Image& elevation_rad,
                UnknownIndex* index, std::vector<double>* phi,
                ElevationDiagnosis* diagnosis) {
  const double bound = data.sonar->max_elevation_rad();
  *index = UnknownIndex(elevation_rad.rows(), elevation_rad.cols());
  phi->clear();
  for (size_t p = 0; p < index->size(); ++p) {
    if (!data.mask[p]) continue;
    ++diagnosis->num_pixels;
    const double v = elevation_rad.data()[p];
    if (!std::isfinite(v)) continue;
    index->Add(p);
    phi->push_back(std::min(std::max(v, -bound), bound));
  }
  diagnosis->num_solved_pixels = static_cast<int>(phi->size());
}

// What the data rows of the linearized objective give: H_data's diagonal,
// and the observed rows' count m and residual sum of squares.
struct DataLinearization {
  std::vector<double> information;  // per unknown, Σ J² over data rows
  int num_observed_rows = 0;
  double sum_squares = 0.0;
};

// A residual block's loss applied to its residuals and (one-column)
// Jacobians as Ceres's corrector does for Problem::Evaluate with
// apply_loss_function: r ← √ρ' r / (1 − α), J ← √ρ' (J − α r rᵀJ / |r|²),
// α = 1 − √(1 + 2 |r|² ρ'' / ρ') (α = 0 where ρ'' <= 0: the robust losses).
void ApplyLoss(const ceres::LossFunction* loss, int num_blocks,
               std::vector<double>* residuals,
               std::vector<double*>* jacobians) {
  if (loss == nullptr) return;
  double sq_norm = 0.0;
  for (double r : *residuals) sq_norm += r * r;
  double rho[3];
  loss->Evaluate(sq_norm, rho);
  const double sqrt_rho1 = std::sqrt(rho[1]);
  double residual_scaling = sqrt_rho1, alpha_sq_norm = 0.0;
  if (sq_norm > 0.0 && rho[2] > 0.0) {
    const double alpha = 1.0 - std::sqrt(1.0 + 2.0 * sq_norm * rho[2] / rho[1]);
    residual_scaling = sqrt_rho1 / (1.0 - alpha);
    alpha_sq_norm = alpha / sq_norm;
  }
  const int m = static_cast<int>(residuals->size());
  for (int i = 0; i < num_blocks; ++i) {
    double* j = (*jacobians)[i];
    if (j == nullptr) continue;
    double r_dot_j = 0.0;
    for (int r = 0; r < m; ++r) r_dot_j += (*residuals)[r] * j[r];
    for (int r = 0; r < m; ++r) {
      j[r] = sqrt_rho1 * (j[r] - alpha_sq_norm * (*residuals)[r] * r_dot_j);
    }
  }
  for (double& r : *residuals) r *= residual_scaling;
}

// One residual block evaluated directly at the objective's current point,
// the robust loss applied as Ceres's corrector does: its residuals, and its
// Jacobian in the elevations only (motion blocks stay fixed), one column
// per parameter block, nullptr where the block is not an elevation.
struct BlockLinearization {
  std::vector<double> residuals;
  std::vector<double*> jacobians;  // into values; [block][residual]
  std::vector<int> unknowns;       // the elevation's index, or -1
  std::vector<double> values;
};

bool LinearizeBlock(const ElevationObjective::Term& term,
                    const std::vector<double>& phi, BlockLinearization* out) {
  const int m = term.cost->num_residuals();
  const int k = term.num_parameters;
  out->residuals.resize(m);
  out->values.assign(static_cast<size_t>(m) * k, 0.0);
  out->jacobians.assign(k, nullptr);
  out->unknowns.assign(k, -1);
  for (int i = 0; i < k; ++i) {
    const double* b = term.parameters[i];
    if (b >= phi.data() && b < phi.data() + phi.size()) {
      out->jacobians[i] = out->values.data() + static_cast<size_t>(i) * m;
      out->unknowns[i] = static_cast<int>(b - phi.data());
    }
  }
  if (!term.cost->Evaluate(term.parameters, out->residuals.data(),
                           out->jacobians.data())) {
    return false;
  }
  ApplyLoss(term.loss, k, &out->residuals, &out->jacobians);
  return true;
}

// The objective's data rows at the point (the solver's, photometric model
// included, its gain fields fitted at the point), linearized with the
// robust L1 folded in.
bool LinearizeData(const ElevationSolverOptions& solver_options,
                   const ElevationProblemData& data,
                   ElevationObjective* objective,
                   DataLinearization* linearization) {
  CHECK(objective->holding() == ElevationObjective::Holding::kTermsOnly);
  if (solver_options.photometric_compensation) objective->FitCompensation();
  if (solver_options.photometric_model) {
    std::vector<GainField> gain_fields;
    FitGainFields(solver_options.gain_field, data, objective->warps(),
                  &objective->cache(), &gain_fields,
                  solver_options.num_threads);
  }
  // The cache at the point, with the gains just fitted.
  objective->cache().Update();
  // Each term evaluated directly (as SmoothnessAtZero does): the cache is
  // current, and only the squares of the Jacobian's columns are needed.
  const std::vector<double>& phi = objective->phi();
  const std::vector<uint8_t>& observed = objective->data_row_observed();
  linearization->information.assign(phi.size(), 0.0);
  BlockLinearization b;
  size_t row = 0;
  for (int t = 0; t < objective->num_data_terms(); ++t) {
    const ElevationObjective::Term term = objective->data_term(t);
    if (!LinearizeBlock(term, phi, &b)) return false;
    const int k = term.num_parameters;
    for (size_t r = 0; r < b.residuals.size(); ++r, ++row) {
      for (int i = 0; i < k; ++i) {
        if (b.jacobians[i] == nullptr) continue;
        const double j = b.jacobians[i][r];
        linearization->information[b.unknowns[i]] += j * j;
      }
      if (row < observed.size() && observed[row]) {
        ++linearization->num_observed_rows;
        linearization->sum_squares += b.residuals[r] * b.residuals[r];
      }
    }
  }
  return true;
}

}  // namespace

bool GaussNewtonStep(double bound, ElevationObjective* objective) {
  CHECK(objective->holding() == ElevationObjective::Holding::kTermsOnly);
  objective->cache().Update();
  std::vector<double>& phi = objective->phi();
  const int n = static_cast<int>(phi.size());
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Triplet<double>> entries;
  BlockLinearization b;
  const int num_data = objective->num_data_terms();
  const int num_terms = num_data + objective->num_smoothness_terms();
  for (int t = 0; t < num_terms; ++t) {
    const ElevationObjective::Term term =
        t < num_data ? objective->data_term(t)
                     : objective->smoothness_term(t - num_data);
    if (!LinearizeBlock(term, phi, &b)) return false;
    const int k = term.num_parameters;
    const int m = static_cast<int>(b.residuals.size());
    for (int i = 0; i < k; ++i) {
      if (b.jacobians[i] == nullptr) continue;
      for (int r = 0; r < m; ++r) {
        gradient[b.unknowns[i]] += b.jacobians[i][r] * b.residuals[r];
      }
      for (int j = 0; j < k; ++j) {
        if (b.jacobians[j] == nullptr) continue;
        double product = 0.0;
        for (int r = 0; r < m; ++r) {
          product += b.jacobians[i][r] * b.jacobians[j][r];
        }
        if (product != 0.0) {
          entries.emplace_back(b.unknowns[i], b.unknowns[j], product);
        }
      }
    }
  }
  Eigen::SparseMatrix<double> normal(n, n);
  normal.setFromTriplets(entries.begin(), entries.end());
  // Ceres's Levenberg-Marquardt damping at its initial radius 1e4: the
  // diagonal, clamped to [1e-6, 1e32], over the radius.
  for (int v = 0; v < n; ++v) {
    normal.coeffRef(v, v) += std::clamp(normal.coeff(v, v), 1e-6, 1e32) / 1e4;
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower,
                        Eigen::AMDOrdering<int>>
      ldlt(normal);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd step = ldlt.solve(-gradient);
  for (int v = 0; v < n; ++v) {
    phi[v] = std::clamp(phi[v] + step[v], -bound, bound);
  }
  return true;
}

namespace {

// The scales' discrepancy d (elevation_diagnosis.h) per unknown: φ̂ minus
// the coarse level's optimum near φ̂, upsampled; 0 where the coarse level
// has no estimate, and everywhere when the problem is too small to halve.
std::vector<double> ScaleDiscrepancy(const ElevationSolverOptions& options,
                                     int iterations,
                                     const ElevationProblemData& data,
                                     const UnknownIndex& index,
                                     const std::vector<double>& phi) {
  std::vector<double> discrepancy(phi.size(), 0.0);
  CoarseProblem coarse;
  if (!HalveProblem(data, &coarse)) return discrepancy;
  const int rows = coarse.data.target.rows(), cols = coarse.data.target.cols();
  const double bound = coarse.data.sonar->max_elevation_rad();
  // The coarse start: φ̂'s mean over each coarse pixel's 2x2 block.
  UnknownIndex coarse_index(rows, cols);
  std::vector<double> coarse_phi;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      const size_t q = static_cast<size_t>(i) * cols + j;
      if (!coarse.data.mask[q]) continue;
      double sum = 0.0;
      int count = 0;
      for (int a = 0; a < 2; ++a) {
        for (int b = 0; b < 2; ++b) {
          const int v =
              index[static_cast<size_t>(2 * i + a) * index.cols() + 2 * j + b];
          if (v >= 0) sum += phi[v], ++count;
        }
      }
      if (count == 0) continue;
      coarse_index.Add(q);
      coarse_phi.push_back(std::clamp(sum / count, -bound, bound));
    }
  }
  if (coarse_phi.empty()) return discrepancy;
  ElevationSolverOptions coarse_options = options;
  coarse_options.refine_motion = false;
  // Its steps are GaussNewtonStep's, so it needs no Ceres problem.
  ElevationObjective objective(coarse_options, coarse.data,
                               std::move(coarse_index), std::move(coarse_phi),
                               {}, ElevationObjective::Holding::kTermsOnly);
  // The gains fitted at the level's start, as the solver does.
  if (coarse_options.photometric_compensation) objective.FitCompensation();
  if (coarse_options.photometric_model) {
    std::vector<GainField> gain_fields;
    FitGainFields(coarse_options.gain_field, coarse.data, objective.warps(),
                  &objective.cache(), &gain_fields, coarse_options.num_threads);
  }
  // The start and every step are clamped to the bounds already.
  for (int k = 0; k < iterations; ++k) {
    if (!GaussNewtonStep(bound, &objective)) break;
  }
  const Image upsampled = UpsampleElevation(
      ToImage(objective.index(), objective.phi()), index.rows(), index.cols());
  for (int v = 0; v < index.num_unknowns(); ++v) {
    const double up = upsampled.data()[index.pixel(v)];
    if (std::isfinite(up)) discrepancy[v] = phi[v] - up;
  }
  return discrepancy;
}

// The posterior's noise model, measured at the point (only the posterior
// needs it: `filter` and the diagnosis at the truth skip its cost).
void MeasureNoise(const DiagnosisOptions& options,
                  const ElevationProblemData& data,
                  const ElevationObjective& objective, ResidualNoise* noise,
                  ElevationDiagnosis* diagnosis) {
  if (options.posterior) {
    MeasureResidualNoise(data, objective.index(), objective.phi(),
                         objective.cache(), noise);
  }
  diagnosis->noise_scale = noise->scale;
  for (int axis = 0; axis < 2; ++axis) {
    diagnosis->residual_correlation[axis] = noise->correlation[axis];
  }
  diagnosis->score_inflation = noise->score_inflation;
}

// σ_data = sqrt(s² / H_data,pp) per unknown (+inf without information),
// and the summaries over it: rank, observable fraction, verdict, median.
std::vector<double> DataSigma(const DiagnosisOptions& options,
                              const std::vector<double>& information,
                              double residual_variance, double aperture,
                              ElevationDiagnosis* diagnosis) {
  const double inf = std::numeric_limits<double>::infinity();
  diagnosis->sigma_threshold_rad = options.observable_sigma_fraction * aperture;
  diagnosis->rank_threshold_rad = aperture / std::sqrt(12.0);
  std::vector<double> sigma_data(information.size());
  int observable = 0;
  for (size_t v = 0; v < information.size(); ++v) {
    sigma_data[v] = information[v] > 0.0
                        ? std::sqrt(residual_variance / information[v])
                        : inf;
    if (sigma_data[v] < diagnosis->sigma_threshold_rad) ++observable;
    if (sigma_data[v] < diagnosis->rank_threshold_rad) {
      ++diagnosis->effective_rank;
    }
  }
  diagnosis->observable_fraction =
      static_cast<double>(observable) / diagnosis->num_pixels;
  diagnosis->verdict =
      DiagnosisVerdict(options, diagnosis->observable_fraction);
  diagnosis->degenerate = diagnosis->verdict == FrameVerdict::kDegenerate;
  diagnosis->median_sigma_data_rad = MedianWithoutNaN(sigma_data);
  return sigma_data;
}

}  // namespace

bool DiagnoseElevation(const DiagnosisOptions& options,
                       const ElevationSolverOptions& solver_options,
                       const ElevationProblemData& data,
                       const Image& elevation_rad,
                       ElevationDiagnosis* diagnosis, std::string* error) {
  const double start = Now();
  *diagnosis = ElevationDiagnosis();
  if (!CheckDiagnosisInputs(options, solver_options, data, elevation_rad,
                            error)) {
    return false;
  }
  const double bound = data.sonar->max_elevation_rad();
  UnknownIndex index;
  std::vector<double> phi;
  UnknownsAt(data, elevation_rad, &index, &phi, diagnosis);
  const int n = static_cast<int>(phi.size());
  if (n == 0) {
    return Fail(error, "no mask pixel has a finite elevation to diagnose");
  }

  // σ_data is the data's information alone: without the posterior the
  // objective needs no smoothness blocks (a third of its build and
  // evaluation time at 512x128).
  ElevationSolverOptions objective_options = solver_options;
  if (!options.posterior) objective_options.lambda_s = 0.0;
  // The Laplace approximation needs the cost's own curvature (robust_l1.h).
  objective_options.reweighted_steps = false;
  // Every block is evaluated directly: no Ceres problem.
  ElevationObjective objective(objective_options, data, std::move(index),
                               std::move(phi), {},
                               ElevationObjective::Holding::kTermsOnly);
  DataLinearization linearization;
  if (!LinearizeData(solver_options, data, &objective, &linearization)) {
    return Fail(error, "the cost could not be evaluated at the elevations");
  }
  // σ_data (the observability) uses the cost's own residual variance s².
  const int m = linearization.num_observed_rows;
  const double s2 = linearization.sum_squares / std::max(1, m - n);
  diagnosis->num_residuals = m;
  diagnosis->residual_variance = s2;
  ResidualNoise noise;
  MeasureNoise(options, data, objective, &noise, diagnosis);
  diagnosis->evaluate_seconds = Now() - start;

  const std::vector<double> sigma_data =
      DataSigma(options, linearization.information, s2, 2.0 * bound, diagnosis);
  // The posterior σ (the header's Laplace approximation).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> sigma(n, nan);
  diagnosis->median_sigma_rad = nan;
  if (options.posterior) {
    const double inversion_start = Now();
    Eigen::SparseMatrix<double> smoothness_at_zero;
    if (!SmoothnessAtZero(&objective, &smoothness_at_zero)) {
      return Fail(error, "the smoothness could not be evaluated");
    }
    // The scales' discrepancy, where the data inform the posterior at all
    // (a degenerate frame's σ is the bounds' prior).
    std::vector<double> discrepancy;
    if (options.scale_discrepancy && !diagnosis->degenerate) {
      const double discrepancy_start = Now();
      discrepancy =
          ScaleDiscrepancy(solver_options, options.scale_discrepancy_iterations,
                           data, objective.index(), objective.phi());
      diagnosis->scale_discrepancy_rad =
          ToImage(objective.index(), discrepancy);
      diagnosis->scale_discrepancy_seconds = Now() - discrepancy_start;
    }
    if (!PosteriorSigma(smoothness_at_zero, solver_options.lambda_s,
                        solver_options.smoothness_l1_scale,
                        linearization.information, sigma_data, noise,
                        discrepancy, objective.phi(), bound, diagnosis, &sigma,
                        error)) {
      return false;
    }
    diagnosis->inversion_seconds =
        Now() - inversion_start - diagnosis->scale_discrepancy_seconds;
    diagnosis->median_sigma_rad = MedianWithoutNaN(sigma);
  }
  diagnosis->sigma_data_rad = ToImage(objective.index(), sigma_data);
  diagnosis->sigma_rad = ToImage(objective.index(), sigma);
  diagnosis->total_seconds = Now() - start;
  return true;
}

}  // namespace fls3d
