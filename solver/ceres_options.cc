#include "solver/ceres_options.h"

namespace fls3d {

ceres::Solver::Options CeresSolverOptions(
    const ElevationSolverOptions& options) {
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  switch (options.linear_solver) {
    case LinearSolver::kEigenSparseNormalCholesky:
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
      break;
    case LinearSolver::kCgnr:
      solver_options.linear_solver_type = ceres::CGNR;
      solver_options.preconditioner_type = ceres::JACOBI;
      break;
    case LinearSolver::kSparseNormalCholesky:
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      solver_options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
      break;
  }
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  // With bounds on the elevations, Ceres follows every trust-region step
  // with a projected Armijo line search, one or more extra cost evaluations
  // per iteration (15% of a solve). Plus() projects onto the bounds anyway,
  // and the line search changed no solution we measured (docs/speed.md).
  solver_options.max_num_line_search_step_size_iterations = 0;
  // Ceres's Levenberg-Marquardt damps with diag(JᵀJ), so scaling J's columns
  // to unit norm first changes no step: on ω_x 000000 the map is the same to
  // the bit without it. The scaling cost 2.6% of a solve's instructions
  // (two passes over J per iteration). The motion blocks' columns mix
  // radians and metres with the elevations, so they keep it.
  solver_options.jacobi_scaling = options.refine_motion;
  solver_options.num_threads = options.num_threads;
  solver_options.minimizer_progress_to_stdout = options.verbose;
  solver_options.logging_type =
      options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  return solver_options;
}

}  // namespace fls3d
