#include "solver/motion_posterior.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>

namespace fls3d {
namespace {

double Now() {
  using Clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// The Jacobian of the data and smoothness rows in (φ, ξ) at the objective's
// current values, and s² over the observed data rows
// (ElevationObjective::data_row_observed).
bool JointJacobian(ElevationObjective* objective,
                   Eigen::SparseMatrix<double>* j, double* residual_variance) {
  std::vector<MotionBlock>& motions = objective->motion_blocks();
  const int n = static_cast<int>(objective->phi().size());
  const int q = 6 * static_cast<int>(motions.size());
  objective->cache().Update();
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = true;
  evaluate.residual_blocks = objective->data_blocks();
  evaluate.residual_blocks.insert(evaluate.residual_blocks.end(),
                                  objective->smoothness_blocks().begin(),
                                  objective->smoothness_blocks().end());
  for (double& v : objective->phi()) evaluate.parameter_blocks.push_back(&v);
  for (MotionBlock& b : motions) evaluate.parameter_blocks.push_back(b.data());
  double cost = 0.0;
  std::vector<double> residuals;
  ceres::CRSMatrix jacobian;
  objective->LinearizeExactly(true);
  const bool evaluated = objective->problem().Evaluate(
      evaluate, &cost, &residuals, nullptr, &jacobian);
  objective->LinearizeExactly(false);
  if (!evaluated) return false;
  const std::vector<uint8_t>& observed = objective->data_row_observed();
  const int data_rows = static_cast<int>(observed.size());
  // J in (φ, ξ): the rotation's tangent δ is ω / 2, so dr/dω = (dr/dδ) / 2.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(jacobian.values.size());
  int m = 0;
  double sum_squares = 0.0;
  for (int row = 0; row < jacobian.num_rows; ++row) {
    for (int e = jacobian.rows[row]; e < jacobian.rows[row + 1]; ++e) {
      const int col = jacobian.cols[e];
      double v = jacobian.values[e];
      if (col >= n && (col - n) % 6 < 3) v *= 0.5;
      entries.emplace_back(row, col, v);
    }
    if (row < data_rows && observed[row]) {
      ++m;
      sum_squares += residuals[row] * residuals[row];
    }
  }
  *j = Eigen::SparseMatrix<double>(jacobian.num_rows, n + q);
  j->setFromTriplets(entries.begin(), entries.end());
  *residual_variance = sum_squares / std::max(1, m - n - q);
  return true;
}

// ElevationErrorFromMotion from A (n x 6 S) and S⁻¹.
void ElevationErrorOf(const Eigen::MatrixXd& a, const Eigen::MatrixXd& marginal,
                      int num_sources, ElevationErrorFromMotion* out) {
  const int n = static_cast<int>(a.rows());
  const double mean_abs = std::sqrt(2.0 / 3.14159265358979323846);
  const Eigen::MatrixXd a_marginal = a * marginal;
  out->sigma_rad.resize(n);
  double sum = 0.0;
  for (int v = 0; v < n; ++v) {
    out->sigma_rad[v] =
        std::sqrt(std::max(0.0, a_marginal.row(v).dot(a.row(v))));
    sum += out->sigma_rad[v];
  }
  out->mean_abs_error_rad = n > 0 ? mean_abs * sum / n : 0.0;
  for (int k = 0; k < 6; ++k) {
    Eigen::MatrixXd a_k(n, num_sources), m_k(num_sources, num_sources);
    for (int s = 0; s < num_sources; ++s) {
      a_k.col(s) = a.col(6 * s + k);
      for (int u = 0; u < num_sources; ++u) {
        m_k(s, u) = marginal(6 * s + k, 6 * u + k);
      }
    }
    const Eigen::MatrixXd am = a_k * m_k;
    double sum_k = 0.0;
    for (int v = 0; v < n; ++v) {
      sum_k += std::sqrt(std::max(0.0, am.row(v).dot(a_k.row(v))));
    }
    out->mean_abs_error_of_component_rad[k] =
        n > 0 ? mean_abs * sum_k / n : 0.0;
  }
}

// Each source's σ from the joint precision `h` (n elevations, then 6 per
// source) with its navigation prior added: marginal (by the Schur
// complement of H_φφ), given the elevation, and the correlation between.
bool MotionSigmas(const Eigen::SparseMatrix<double>& h,
                  ElevationObjective* objective, MotionPosterior* posterior,
                  std::string* error) {
  const int n = static_cast<int>(objective->phi().size());
  const int num_sources = static_cast<int>(objective->motion_blocks().size());
  const int q = 6 * num_sources;
  // H_φφ with a 1e-6 share of the bounds' uniform precision (12 /
  // aperture², as the diagnosis): unseen directions stay factorizable.
  Eigen::SparseMatrix<double> h_phi = h.topLeftCorner(n, n);
  const double aperture = 2.0 * objective->data().sonar->max_elevation_rad();
  for (int k = 0; k < n; ++k) {
    h_phi.coeffRef(k, k) += 1e-6 * 12.0 / (aperture * aperture);
  }
  const Eigen::MatrixXd h_phi_xi = Eigen::MatrixXd(h.block(0, n, n, q));
  Eigen::MatrixXd h_xi = Eigen::MatrixXd(h.block(n, n, q, q));
  for (int s = 0; s < num_sources; ++s) {
    SourceMotionPosterior source;
    source.prior_sigma = objective->motion_prior_sigma()[s];
    for (int k = 0; k < 6; ++k) {
      h_xi(6 * s + k, 6 * s + k) += 1.0 / std::pow(source.prior_sigma[k], 2);
    }
    posterior->sources.push_back(source);
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> cholesky(h_phi);
  if (cholesky.info() != Eigen::Success) {
    *error =
        "the elevation block of the joint Hessian is not positive definite";
    return false;
  }
  const Eigen::MatrixXd a = cholesky.solve(h_phi_xi);  // H_φφ⁻¹ H_φξ
  const Eigen::MatrixXd schur = h_xi - h_phi_xi.transpose() * a;
  const Eigen::MatrixXd marginal = schur.inverse();
  ElevationErrorOf(a, marginal, num_sources, &posterior->elevation_error);
  const Eigen::MatrixXd given = h_xi.inverse();
  for (int s = 0; s < num_sources; ++s) {
    SourceMotionPosterior& source = posterior->sources[s];
    for (int k = 0; k < 6; ++k) {
      const int i = 6 * s + k;
      source.posterior_sigma[k] = std::sqrt(std::max(0.0, marginal(i, i)));
      source.sigma_given_elevation[k] = std::sqrt(std::max(0.0, given(i, i)));
      source.correlation_with_elevation[k] = std::sqrt(
          std::max(0.0, 1.0 - given(i, i) / std::max(marginal(i, i), 1e-300)));
      source.fixed_by_images[k] =
          source.posterior_sigma[k] < kMotionFixedRatio * source.prior_sigma[k];
    }
  }
  return true;
}

}  // namespace

bool MotionPosteriorOf(ElevationObjective* objective, double variance_inflation,
                       MotionPosterior* posterior, std::string* error) {
  const double start = Now();
  *posterior = MotionPosterior();
  Eigen::SparseMatrix<double> j;
  double s2 = 0.0;
  // Motions held constant (motion_coarsest_level_only) are linearized too:
  // their σ is what the images and the prior leave.
  std::vector<double*> held;
  for (MotionBlock& b : objective->motion_blocks()) {
    if (objective->problem().IsParameterBlockConstant(b.data())) {
      held.push_back(b.data());
      objective->problem().SetParameterBlockVariable(b.data());
    }
  }
  const bool evaluated = JointJacobian(objective, &j, &s2);
  for (double* b : held) objective->problem().SetParameterBlockConstant(b);
  if (!evaluated) {
    *error = "the cost could not be evaluated at the solution";
    return false;
  }
  posterior->residual_variance = s2;
  const Eigen::SparseMatrix<double> h =
      (Eigen::SparseMatrix<double>(j.transpose()) * j) /
      (variance_inflation * s2);
  if (!MotionSigmas(h, objective, posterior, error)) return false;
  posterior->seconds = Now() - start;
  return true;
}

}  // namespace fls3d
