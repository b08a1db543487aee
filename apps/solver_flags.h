// The solver's flags (--beta, --lambda_r, --pyramid_levels, ...), defined in
// solve_command.cc and shared by every command that solves (solve, label).
#ifndef FLS3D_APPS_SOLVER_FLAGS_H_
#define FLS3D_APPS_SOLVER_FLAGS_H_

#include <string>

#include "solver/elevation_solver.h"

namespace fls3d {

// The options the flags ask for; num_threads from --threads (0 = all cores).
// False with "linear_solver = ..." for an unknown --linear_solver; not yet
// checked otherwise (call Check()).
bool SolverOptionsFromFlags(ElevationSolverOptions* options,
                            std::string* error);

}  // namespace fls3d

#endif  // FLS3D_APPS_SOLVER_FLAGS_H_
