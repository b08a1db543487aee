// The Ceres options of an elevation refinement, from the solver's options:
// one definition for the solve's levels and the diagnosis's coarse re-solve,
// so that both step alike.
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
