// The navigation prior's weight against the data (refine_motion,
// ElevationSolverOptions::calibrate_motion_prior).
//
// The solver's data cost is not a negative log-likelihood: it is a robust L1
// over many pixels whose errors are correlated (speckle, the resolution
// cell, the renderer's model error). Summed with a unit-weight prior
// ½ |ξ/σ|², it lets the motion drift along weakly observed directions far
// beyond σ (t_z by 30 mm on t_z triplets with exact poses, issue 16).
// motion_posterior.h reads the data's information as JᵀJ / (F s²): the cost
// ½ Σ r² is F s² times the data's negative log-likelihood. The prior's cost
// then belongs at the same scale: F_s s² · ½ |ξ_s/σ_s|², with
//   s²  = Σ r² / m over the m observed data rows at the current values
//         (cost units, as motion_posterior's),
//   F_s = PoolingInflation over the pixels source s sees (residual_noise.h):
//         a motion pools all of them, so their correlation inflates its
//         variance by F_s.
// The weight is never below 1 (the uncalibrated prior): on small clean
// images F s² falls far below 1 (0.05-0.07 on the 128x32 analytic plane of
// motion_refinement_test), the prior's pull then lies below the solver's
// function tolerance, and the motion along the directions the images cannot
// see (motion_posterior.h's gauge) stays wherever the data's pull left it;
// there the weaker prior cut ω_z's error 2.8x instead of 10x and doubled the
// MAE. On 512x128 sonar images F s² is 40-ish (F ~ 760).
#ifndef FLS3D_SOLVER_MOTION_PRIOR_WEIGHT_H_
#define FLS3D_SOLVER_MOTION_PRIOR_WEIGHT_H_

#include <vector>

#include "solver/elevation_objective.h"

namespace fls3d {

struct MotionPriorWeights {
  double residual_variance = 0.0;  // s² [cost units]
  std::vector<double> inflation;   // F_s per source
  std::vector<double> weight;      // max(1, F_s s²) per source (1: no s²)

  // The mean F over the sources, at least 1: the variance inflation of the
  // motions' posterior (MotionPosteriorOf).
  double PosteriorInflation() const;
};

// At the objective's current values (the level's start). The objective must
// have been built with refine_motion.
MotionPriorWeights MeasureMotionPriorWeights(ElevationObjective* objective);

// Measures the weights and sets them on the objective's priors.
MotionPriorWeights CalibrateMotionPrior(ElevationObjective* objective);

// The motions alone, the elevation held, refined for `iterations`
// Levenberg-Marquardt steps under the priors as they are weighted now
// (options: threads and context). With the elevation known the images see
// every motion component, the ones the elevation's scale and offset absorb
// too (motion_posterior.h), so this fits the motions to the start
// elevations, the misfit the pose errors add to the residuals goes, and
// F s² measured afterwards is the data's, not the navigation's.
void AlignMotions(const ElevationSolverOptions& options, int iterations,
                  ElevationObjective* objective);

// What a level does to its motion blocks before the refinement
// (elevation_solver.cc): with options.motion_coarsest_level_only and a
// coarser level's motions as the start (`from_coarser_level`), holds them
// constant; otherwise aligns them (motion_alignment_iterations > 0) and
// measures the weights (calibrate_motion_prior).
void PrepareMotionRefinement(const ElevationSolverOptions& options,
                             bool from_coarser_level,
                             ElevationObjective* objective);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_PRIOR_WEIGHT_H_
