// Coarse-to-fine support for the elevation solver: a problem at half the
// resolution (2x2 pixel blocks averaged, with the sonar geometry whose bin
// and beam centres are the blocks' centres), and the upsampling of its
// solution back to the finer grid as an initialization.
#ifndef FLS3D_SOLVER_ELEVATION_PYRAMID_H_
#define FLS3D_SOLVER_ELEVATION_PYRAMID_H_

#include <memory>

#include "solver/elevation_problem.h"

namespace fls3d {

struct CoarseProblem {
  std::unique_ptr<SonarModel> sonar;  // owned: data.sonar points here
  ElevationProblemData data;
};

// False when the problem is too small to halve (fewer than 4 rows or beams
// at the coarse level). A coarse pixel is in the mask when all four of its
// fine pixels are.
bool HalveProblem(const ElevationProblemData& fine, CoarseProblem* coarse);

// The coarse elevation map sampled at the fine pixels' centres (bilinear over
// the finite neighbours; NaN where none is finite).
Image UpsampleElevation(const Image& coarse, int fine_rows, int fine_cols);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ELEVATION_PYRAMID_H_
