// The posterior of the refined source motions (elevation_solver.h,
// refine_motion) from the joint Gauss-Newton Hessian of the elevation map and
// the motions: which motion components the images fixed, and which the
// navigation prior still carries. The paper's degeneracy read the other way
// round: where the elevation cannot be seen, neither can the motion that
// moves pixels like it.
//
// At the objective's current values, with J the Jacobian of the data and
// smoothness rows in (φ, ξ) (ξ = (ω rad, δt m), motion_block.h) and s² the
// data rows' residual variance Σ r² / (m - n) (as the diagnosis's,
// elevation_diagnosis.h), times `variance_inflation` for correlated
// residuals:
//   H = JᵀJ / (F s²) + diag(0, Σ_prior⁻¹)
// The motions' marginal covariance is the inverse of the Schur complement
//   S = H_ξξ - H_ξφ H_φφ⁻¹ H_φξ   (H_φφ by sparse Cholesky, 6 S columns per
// source), and their covariance with the elevation map known, H_ξξ⁻¹. The
// multiple correlation of a component with the whole elevation map is then
//   ρ = sqrt(1 - [H_ξξ⁻¹]_kk / [S⁻¹]_kk)
// (0: the elevation does not trade off against it; near 1: the images fix
// it only together with the elevation, so the prior carries it).
#ifndef FLS3D_SOLVER_MOTION_POSTERIOR_H_
#define FLS3D_SOLVER_MOTION_POSTERIOR_H_

#include <string>
#include <vector>

#include "solver/elevation_objective.h"
#include "solver/motion_block.h"

namespace fls3d {

struct MotionPosterior {
  std::vector<SourceMotionPosterior> sources;
  double residual_variance = 0.0;  // s² (before the inflation)
  ElevationErrorFromMotion elevation_error;
  double seconds = 0.0;
};

// `objective` must have been built with refine_motion (its blocks at the
// point to linearize, e.g. the solution); `variance_inflation` >= 1. False
// with a message when the Jacobian cannot be evaluated or H_φφ is not
// positive definite.
bool MotionPosteriorOf(ElevationObjective* objective, double variance_inflation,
                       MotionPosterior* posterior, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_POSTERIOR_H_
