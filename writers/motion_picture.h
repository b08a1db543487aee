// NAME.motion.png (solve --refine_motion): the correction the refinement
// made to each source's navigation motion, for people (report.json's
// refined_motions holds the numbers).
//
// One plot per source (prev, next), x = the six components (0..5 = ω_x, ω_y,
// ω_z, t_x, t_y, t_z), y in units of that component's prior σ so rotations
// and translations share an axis: the navigation's motion is the line y = 0,
// the refined motion a solid line with dashed ± posterior σ bounds, and,
// when the true motions are known (a simulated sequence's frames_true.csv),
// the truth. The refinement helped where "refined" lies nearer "true" than
// 0 does, within its σ band.
#ifndef FLS3D_WRITERS_MOTION_PICTURE_H_
#define FLS3D_WRITERS_MOTION_PICTURE_H_

#include <vector>

#include "io/pictures.h"
#include "solver/elevation_solver.h"

namespace fls3d {

// `solution` from refine_motion (a correction and a posterior per source);
// `true_correction`: ξ(true, navigation) per source (motion_block.h's
// MotionDifference), or nullptr.
Picture MotionCorrectionPicture(
    const ElevationSolution& solution,
    const std::vector<MotionVector>* true_correction);

}  // namespace fls3d

#endif  // FLS3D_WRITERS_MOTION_PICTURE_H_
