// The Ceres options of an elevation refinement, from the solver's options:
// one definition for the solve's levels and for the test that holds the
// diagnosis's own Gauss-Newton step (GaussNewtonStep) to Ceres's first one.
#ifndef FLS3D_SOLVER_CERES_OPTIONS_H_
#define FLS3D_SOLVER_CERES_OPTIONS_H_

#include <ceres/solver.h>

#include "solver/elevation_solver.h"

namespace fls3d {

// Levenberg-Marquardt with the options' linear solver, iteration cap,
// tolerance and threads; silent unless `options.verbose`.
ceres::Solver::Options CeresSolverOptions(
    const ElevationSolverOptions& options);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_CERES_OPTIONS_H_
