// --refine_motion, --motion_prior_rot_deg and --motion_prior_trans_m.
#ifndef FLS3D_APPS_MOTION_FLAGS_H_
#define FLS3D_APPS_MOTION_FLAGS_H_

#include <gflags/gflags.h>

#include "solver/elevation_solver.h"

DECLARE_bool(refine_motion);

namespace fls3d {

// Sets the options' refine_motion and prior σ from the flags (not checked).
void ApplyMotionFlags(ElevationSolverOptions* options);

}  // namespace fls3d

#endif  // FLS3D_APPS_MOTION_FLAGS_H_
