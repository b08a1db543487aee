// The inverse warp of the paper's Algorithm 1 on LibTorch tensors, for
// training networks: a batch of target elevation maps lifts every target
// pixel to 3D (Eq. 3), moves it into the source frame, projects it (Eq. 4-5)
// and samples the source with the differentiable grid_sample, so that a loss
// on the warped image back-propagates to the elevation. It computes what
// solver/inverse_warp.h computes for one pixel (same pixel convention, same
// beam table interpolation, same `inside` test, same border-clamped
// bilinear sampling), which the tests check.
#ifndef FLS3D_DISTILL_TORCH_WARP_H_
#define FLS3D_DISTILL_TORCH_WARP_H_

#include <torch/torch.h>

#include <vector>

#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"

namespace fls3d {

struct TorchWarpResult {
  torch::Tensor image;   // (N, 1, H, W) float: source sampled at the warp
  torch::Tensor inside;  // (N, 1, H, W) float 0/1, no gradient: the point
                         // projects into the source fan (InverseWarp)
};

// Where every target pixel lands in the source (InverseWarp::Warp's
// WarpedPixel on tensors), each (N, 1, H, W) in the elevation's dtype.
struct TorchWarpCoordinates {
  torch::Tensor row;            // continuous source row (pixel centres)
  torch::Tensor col;            // continuous source column (pixel centres)
  torch::Tensor elevation_rad;  // elevation seen from the source [rad]
  torch::Tensor inside;         // 0/1, no gradient: WarpedPixel::inside
};

class TorchSonarWarp {
 public:
  // Copies what it needs from `sonar` (ranges, beam azimuths, aperture).
  explicit TorchSonarWarp(const SonarModel& sonar);

  int rows() const { return rows_; }
  int cols() const { return cols_; }

  // elevation_rad: (N, 1, H, W) float target elevations [rad];
  // source: (N, 1, H, W) float source intensities;
  // rotation: (N, 3, 3) and translation: (N, 3) [m], source_from_target
  // (FORMAT.md), any floating dtype. Gradients flow to elevation_rad (and to
  // source). The geometry runs in elevation_rad's dtype, the sampling and
  // both results in source's. Elevations must be finite (the solver's
  // WarpImage skips non-finite ones; here they would sample NaN).
  TorchWarpResult Warp(const torch::Tensor& elevation_rad,
                       const torch::Tensor& source,
                       const torch::Tensor& rotation,
                       const torch::Tensor& translation) const;

  // Algorithm 1, lines 2-4, alone: the source coordinates of every target
  // pixel, computed in the dtype of elevation_rad (rotation and translation
  // are cast to it). Warp samples the source there.
  TorchWarpCoordinates Project(const torch::Tensor& elevation_rad,
                               const torch::Tensor& rotation,
                               const torch::Tensor& translation) const;

 private:
  int rows_ = 0;
  int cols_ = 0;
  double range_min_m_ = 0.0;
  double range_step_m_ = 0.0;
  double max_elevation_rad_ = 0.0;
  // Kept in double and cast to the working dtype at use, so that a double
  // warp keeps the solver's precision and a float warp loses nothing more.
  torch::Tensor range_of_row_;  // (H) range-bin centres [m], double
  torch::Tensor beam_rad_;      // (W) beam-centre azimuths [rad], double
};

// (N, 3, 3) rotation and (N, 3) translation tensors (float) of N motions.
void MotionTensors(const std::vector<Rigid3d>& source_from_target,
                   torch::Tensor* rotation, torch::Tensor* translation);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_TORCH_WARP_H_
