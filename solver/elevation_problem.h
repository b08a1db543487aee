// The data of one per-frame elevation problem (the paper's Eq. 1): a target
// image, its mask, and the source images with their known motions.
#ifndef FLS3D_SOLVER_ELEVATION_PROBLEM_H_
#define FLS3D_SOLVER_ELEVATION_PROBLEM_H_

#include <cstdint>
#include <string>
#include <vector>

#include "solver/image.h"
#include "solver/mask.h"
#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"

namespace fls3d {

struct ElevationSource {
  Image image;                 // intensities in [0, 1], same size as target
  Rigid3d source_from_target;  // FORMAT.md: inverse(w_f_s) * w_f_t
  // The motion's prior σ for refine_motion (elevation_solver.h): ω_x, ω_y,
  // ω_z [rad], t_x, t_y, t_z [m]; zeros = the solver options' σ.
  Eigen::Matrix<double, 6, 1> motion_prior_sigma =
      Eigen::Matrix<double, 6, 1>::Zero();
};

struct ElevationProblemData {
  const SonarModel* sonar = nullptr;  // must outlive the solve
  Image target;                       // intensities in [0, 1]
  Mask mask;                          // target's shape; non-zero = solve here
  std::vector<ElevationSource> sources;

  // False, naming the field, when sizes disagree with the sonar, values are
  // not finite, the mask is empty, or there is no source.
  bool Check(std::string* error) const;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ELEVATION_PROBLEM_H_
