// The motion refinement's flags (solver/elevation_solver.h, refine_motion),
// shared by solve, label (through SolverOptionsFromFlags) and diagnose.
#include "apps/motion_flags.h"

#include <gflags/gflags.h>

DEFINE_bool(refine_motion, false,
            "Refine each source's motion jointly with the elevation, under a "
            "Gaussian prior at the navigation's (docs/motion_refinement.md).");
DEFINE_double(motion_prior_rot_deg, 0.3,
              "Prior sigma of the navigation's relative rotation, per axis "
              "[deg]; frames.csv's optional sigma columns override it.");
DEFINE_double(motion_prior_trans_m, 0.005,
              "Prior sigma of the navigation's relative translation, per "
              "axis [m]; frames.csv's optional sigma columns override it.");

namespace fls3d {

void ApplyMotionFlags(ElevationSolverOptions* options) {
  options->refine_motion = FLAGS_refine_motion;
  options->motion_prior_rotation_rad = DegToRad(FLAGS_motion_prior_rot_deg);
  options->motion_prior_translation_m = FLAGS_motion_prior_trans_m;
}

}  // namespace fls3d
