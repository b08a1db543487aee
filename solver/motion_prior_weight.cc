#include "solver/motion_prior_weight.h"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <algorithm>
#include <cmath>

#include "solver/residual_noise.h"

namespace fls3d {
namespace {

// s² = Σ r² / m over the observed data rows; 0 when none is observed or the
// cost cannot be evaluated.
double DataResidualVariance(ElevationObjective* objective) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.apply_loss_function = true;
  evaluate.residual_blocks = objective->data_blocks();
  double cost = 0.0;
  std::vector<double> residuals;
  objective->LinearizeExactly(true);
  const bool evaluated = objective->problem().Evaluate(
      evaluate, &cost, &residuals, nullptr, nullptr);
  objective->LinearizeExactly(false);
  if (!evaluated) return 0.0;
  const std::vector<uint8_t>& observed = objective->data_row_observed();
  const size_t rows = std::min(observed.size(), residuals.size());
  double sum_squares = 0.0;
  int m = 0;
  for (size_t row = 0; row < rows; ++row) {
    if (!observed[row]) continue;
    sum_squares += residuals[row] * residuals[row];
    ++m;
  }
  return m > 0 ? sum_squares / m : 0.0;
}

}  // namespace

double MotionPriorWeights::PosteriorInflation() const {
  double mean = 0.0;
  for (double f : inflation) mean += f / static_cast<double>(inflation.size());
  return std::max(1.0, mean);
}

MotionPriorWeights MeasureMotionPriorWeights(ElevationObjective* objective) {
  MotionPriorWeights result;
  objective->cache().Update();
  result.residual_variance = DataResidualVariance(objective);
  ResidualNoise noise;
  MeasureResidualNoise(objective->data(), objective->index(), objective->phi(),
                       objective->cache(), &noise);
  const size_t num_sources = objective->motion_blocks().size();
  const double s2 = result.residual_variance;
  const bool usable = std::isfinite(s2) && s2 > 0.0;
  for (size_t s = 0; s < num_sources; ++s) {
    const double f = s < noise.num_seen.size() && noise.num_seen[s] > 0
                         ? PoolingInflation(noise, noise.num_seen[s])
                         : 1.0;
    result.inflation.push_back(f);
    result.weight.push_back(usable ? std::max(1.0, f * s2) : 1.0);
  }
  return result;
}

MotionPriorWeights CalibrateMotionPrior(ElevationObjective* objective) {
  MotionPriorWeights weights = MeasureMotionPriorWeights(objective);
  objective->SetMotionPriorWeights(weights.weight);
  for (size_t s = 0; s < weights.weight.size(); ++s) {
    VLOG(1) << "motion prior of source " << s << " ("
            << objective->data().target.rows() << "x"
            << objective->data().target.cols()
            << "): s² = " << weights.residual_variance
            << ", F = " << weights.inflation[s]
            << ", weight = " << weights.weight[s];
  }
  return weights;
}

void AlignMotions(const ElevationSolverOptions& options, int iterations,
                  ElevationObjective* objective) {
  if (iterations <= 0) return;
  ceres::Problem& problem = objective->problem();
  for (double& v : objective->phi()) problem.SetParameterBlockConstant(&v);
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  // 6 unknowns per source, each row touching one or two of them.
  solver_options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  for (double& v : objective->phi()) problem.SetParameterBlockVariable(&v);
  VLOG(1) << "motion alignment (" << objective->data().target.rows() << "x"
          << objective->data().target.cols() << "): cost "
          << summary.initial_cost << " -> " << summary.final_cost << " in "
          << summary.iterations.size() << " iterations";
}

void PrepareMotionRefinement(const ElevationSolverOptions& options,
                             bool from_coarser_level,
                             ElevationObjective* objective) {
  if (options.motion_coarsest_level_only && from_coarser_level) {
    for (MotionBlock& block : objective->motion_blocks()) {
      objective->problem().SetParameterBlockConstant(block.data());
    }
    return;
  }
  if (!options.calibrate_motion_prior) return;
  if (options.motion_alignment_iterations > 0) {
    // Under the unit weight: a weight measured now would be the inflated one
    // the alignment is there to avoid.
    const std::vector<MotionBlock> start = objective->motion_blocks();
    objective->SetMotionPriorWeights(std::vector<double>(start.size(), 1.0));
    AlignMotions(options, options.motion_alignment_iterations, objective);
    CalibrateMotionPrior(objective);
    if (!options.motion_alignment_starts_level) {
      objective->motion_blocks() = start;
      objective->cache().Update();
    }
    return;
  }
  CalibrateMotionPrior(objective);
}

}  // namespace fls3d
