// PixelDataCost (pixel_data_cost.h) with the source motions as parameters:
// the same residuals, [photometric_s, ssim_s] per source, differentiated in
// the pixel's φ and in the motion block (motion_block.h) of every source
// that sees the pixel, from the cache's dĨ/dφ and dĨ/dξ
// (WarpCache::EnableMotion). The SSIM window's samples move with the motion
// as the pixels' own warps do (the window's first-order expansion in φ keeps
// its second-order motion term out).
//
// Parameter blocks: φ (1), then one motion block (7) per seen source, in the
// order of `seen`. Residuals as PixelDataCost's, the reweighted form's
// constant row included.
#ifndef FLS3D_SOLVER_MOTION_DATA_COST_H_
#define FLS3D_SOLVER_MOTION_DATA_COST_H_

#include <ceres/cost_function.h>

#include <array>
#include <vector>

#include "solver/pixel_data_cost.h"
#include "solver/warp_cache.h"

namespace fls3d {

class MotionDataCost : public ceres::CostFunction {
 public:
  // As PixelDataCost's constructor; the cache must have motion enabled.
  MotionDataCost(const WarpCache* cache, int pixel, std::vector<int> seen,
                 double target_intensity, int window,
                 const std::array<double, 9>& window_target,
                 const PixelDataCost::Weights& weights);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // As PixelDataCost::TermCosts.
  void TermCosts(double* photometric, double* ssim) const;

 private:
  const WarpCache* cache_;
  int pixel_;
  std::vector<int> seen_;
  int window_;
  double target_intensity_;
  std::array<double, 9> window_target_;
  PixelDataCost::Weights weights_;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_DATA_COST_H_
