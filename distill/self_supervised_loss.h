// The paper's self-supervised loss (Eq. 15-17) on LibTorch tensors: the
// reconstruction loss L_r = β (1 − SSIM) / 2 + (1 − β) |I_t − Ĩ_t| over the
// target mask, and the edge-aware smoothness L_s of Eq. 16, combined as
// L = λr L_r + λs L_s. Terms are those of the Ceres solver (solver/): SSIM on
// 3x3 windows with the constants of solver/ssim.h, (1 − SSIM) / 2, and the
// smoothness on the paper's normalized elevation E = φ / aperture + 1/2
// (aperture = 2 max_elevation_rad; the network's sigmoid output and the unit
// of solver/smoothness_cost.h), so that the two losses weigh alike for the
// network and for the solver.
//
// Choices the paper leaves open:
// - SSIM windows of border pixels reflect the image about the border pixel
//   (monodepth's ReflectionPad2d(1)); the solver instead keeps only windows
//   whose nine pixels are solved.
// - L_r averages over every (pixel, source) pair with mask * inside = 1:
//   Σ_s Σ_p M inside_s ℓ_s(p) / Σ_s Σ_p M inside_s.
// - Eq. 16's |∂(M E)| counts a forward difference (next row = range, next
//   column = azimuth) only when both of its pixels are in the mask, as the
//   solver links only solved neighbours: a step from a mask pixel to a
//   masked-out one (M E = 0) would pull boundary elevations to E = 0. L_s is
//   the sum of these terms divided by the number of mask pixels, i.e. the
//   mean over the mask of each pixel's (up to two) forward terms.
#ifndef FLS3D_DISTILL_SELF_SUPERVISED_LOSS_H_
#define FLS3D_DISTILL_SELF_SUPERVISED_LOSS_H_

#include <torch/torch.h>

#include <string>
#include <vector>

#include "distill/torch_warp.h"

namespace fls3d {

struct SelfSupervisedLossOptions {
  double beta = 0.3;      // SSIM share of the reconstruction loss, [0, 1]
  double lambda_r = 2.0;  // reconstruction weight, >= 0
  double lambda_s = 1.0;  // smoothness weight, >= 0

  // False, naming the field, when a value is out of range or not finite.
  bool Check(std::string* error) const;
};

struct SelfSupervisedLossTerms {
  torch::Tensor total;           // scalar: λr L_r + λs L_s
  torch::Tensor reconstruction;  // scalar L_r: mean over (mask ∩ inside)
                                 // pixels of every source
  torch::Tensor smoothness;      // scalar L_s: mean over the mask
};

// target, mask: (N, 1, H, W) float (mask 0/1); warped: one warp of each
// source into the target view; elevation_rad: (N, 1, H, W) [rad];
// max_elevation_rad: the aperture bound (aperture / 2). Pixels that no source
// sees add nothing to L_r; a batch where no pixel is seen gives L_r = 0.
SelfSupervisedLossTerms SelfSupervisedLoss(
    const torch::Tensor& target, const torch::Tensor& mask,
    const std::vector<TorchWarpResult>& warped,
    const torch::Tensor& elevation_rad, double max_elevation_rad,
    const SelfSupervisedLossOptions& options);

}  // namespace fls3d

#endif  // FLS3D_DISTILL_SELF_SUPERVISED_LOSS_H_
