// The solver's flags (--beta, --lambda_r, --pyramid_levels, ...), defined in
// solve_command.cc and shared by every command that solves (solve, label).
#ifndef FLS3D_APPS_SOLVER_FLAGS_H_
#define FLS3D_APPS_SOLVER_FLAGS_H_

#include "solver/elevation_solver.h"

namespace fls3d {

// The options the flags ask for; num_threads from --threads (0 = all cores).
// Not yet checked (call Check()).
ElevationSolverOptions SolverOptionsFromFlags();

}  // namespace fls3d

#endif  // FLS3D_APPS_SOLVER_FLAGS_H_
