// The warped photometric residual of one target pixel against one source
// (the L1 part of the paper's Eq. 15): e = I_t(p) - I_s(π(p, φ)), where π is
// the inverse warp of Algorithm 1. The L1 norm is applied by the solver as a
// robust loss (ceres::SoftLOneLoss), which is quadratic below its scale and
// linear, |e|, above it.
#ifndef FLS3D_SOLVER_PHOTOMETRIC_COST_H_
#define FLS3D_SOLVER_PHOTOMETRIC_COST_H_

#include <ceres/autodiff_cost_function.h>

#include "solver/inverse_warp.h"

namespace fls3d {

struct PhotometricCost {
  PhotometricCost(const InverseWarp* warp, const Image* source, int row,
                  int col, double target_intensity)
      : warp(warp),
        source(source),
        row(row),
        col(col),
        target_intensity(target_intensity) {}

  // The sample is border-clamped, so the residual stays continuous when φ
  // moves the point across the fan edge during the optimization; whether a
  // source sees the pixel at all is decided once, when the term is built.
  template <typename T>
  bool operator()(const T* const elevation_rad, T* residual) const {
    T intensity;
    warp->WarpAndSample(*source, row, col, elevation_rad[0], &intensity);
    residual[0] = T(target_intensity) - intensity;
    return true;
  }

  static ceres::CostFunction* Create(const InverseWarp* warp,
                                     const Image* source, int row, int col,
                                     double target_intensity) {
    return new ceres::AutoDiffCostFunction<PhotometricCost, 1, 1>(
        new PhotometricCost(warp, source, row, col, target_intensity));
  }

  const InverseWarp* warp;
  const Image* source;
  int row;
  int col;
  double target_intensity;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_PHOTOMETRIC_COST_H_
