#include "distill/self_supervised_loss.h"

#include <cmath>

#include "solver/ssim.h"
#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

// Sums of weights below this count as no pixel (weights are 0/1 counts, so
// any seen pixel gives >= 1); the clamp turns 0 / 0 into 0 / kMinWeight = 0.
constexpr double kMinWeight = 1e-6;

void CheckImage(const torch::Tensor& t, const char* name,
                const torch::Tensor& like) {
  TORCH_CHECK(t.defined() && t.sizes() == like.sizes(), name,
              " must have the target's shape ", like.sizes(), ", got ",
              t.defined() ? t.sizes() : c10::IntArrayRef{});
}

// Per-pixel SSIM (solver/ssim.h) of the 3x3 windows of x and y, (N, 1, H, W):
// population means, variances and covariance by 3x3 average pooling. The
// windows of border pixels reflect the image about the border pixel
// (monodepth's ReflectionPad2d(1)): the window of (0, j) takes row 1 for the
// missing row -1.
torch::Tensor Ssim3x3(const torch::Tensor& x, const torch::Tensor& y) {
  namespace F = torch::nn::functional;
  const F::PadFuncOptions pad =
      F::PadFuncOptions({1, 1, 1, 1}).mode(torch::kReflect);
  const torch::Tensor xp = F::pad(x, pad);
  const torch::Tensor yp = F::pad(y, pad);
  auto mean = [](const torch::Tensor& t) {
    return torch::avg_pool2d(t, /*kernel_size=*/{3, 3}, /*stride=*/{1, 1});
  };
  const torch::Tensor mean_x = mean(xp);
  const torch::Tensor mean_y = mean(yp);
  const torch::Tensor var_x = mean(xp * xp) - mean_x * mean_x;
  const torch::Tensor var_y = mean(yp * yp) - mean_y * mean_y;
  const torch::Tensor cov = mean(xp * yp) - mean_x * mean_y;
  return ((2.0 * mean_x * mean_y + kSsimC1) * (2.0 * cov + kSsimC2)) /
         ((mean_x * mean_x + mean_y * mean_y + kSsimC1) *
          (var_x + var_y + kSsimC2));
}

// Σ w |∂E| e^{-|∂I|} over the forward differences along `dim` (2: range,
// 3: azimuth) whose two pixels are both in the mask.
torch::Tensor EdgeAwareStepSum(const torch::Tensor& e, const torch::Tensor& i,
                               const torch::Tensor& mask, int64_t dim) {
  const int64_t n = e.size(dim);
  auto step = [&](const torch::Tensor& t) {
    return t.narrow(dim, 1, n - 1) - t.narrow(dim, 0, n - 1);
  };
  const torch::Tensor both =
      mask.narrow(dim, 1, n - 1) * mask.narrow(dim, 0, n - 1);
  return (both * torch::abs(step(e)) * torch::exp(-torch::abs(step(i)))).sum();
}

}  // namespace

bool SelfSupervisedLossOptions::Check(std::string* error) const {
  if (!(beta >= 0.0 && beta <= 1.0)) {
    return Fail(error, "beta = " + Num(beta) + " is outside [0, 1]");
  }
  if (!(lambda_r >= 0.0) || !std::isfinite(lambda_r)) {
    return Fail(error,
                "lambda_r = " + Num(lambda_r) + " must be finite and >= 0");
  }
  if (!(lambda_s >= 0.0) || !std::isfinite(lambda_s)) {
    return Fail(error,
                "lambda_s = " + Num(lambda_s) + " must be finite and >= 0");
  }
  return true;
}

SelfSupervisedLossTerms SelfSupervisedLoss(
    const torch::Tensor& target, const torch::Tensor& mask,
    const std::vector<TorchWarpResult>& warped,
    const torch::Tensor& elevation_rad, double max_elevation_rad,
    const SelfSupervisedLossOptions& options) {
  std::string error;
  TORCH_CHECK(options.Check(&error), "SelfSupervisedLossOptions: ", error);
  TORCH_CHECK(std::isfinite(max_elevation_rad) && max_elevation_rad > 0.0,
              "max_elevation_rad = ", max_elevation_rad, " must be > 0");
  TORCH_CHECK(target.defined() && target.dim() == 4 && target.size(1) == 1 &&
                  target.size(2) >= 2 && target.size(3) >= 2,
              "target must be (N, 1, H, W) with H, W >= 2");
  CheckImage(mask, "mask", target);
  CheckImage(elevation_rad, "elevation_rad", target);
  const double beta = options.beta;

  // Eq. 15, per pixel and source, weighted by mask * inside.
  torch::Tensor weighted = torch::zeros({}, target.options());
  torch::Tensor weight = torch::zeros({}, target.options());
  for (const TorchWarpResult& w : warped) {
    CheckImage(w.image, "warped image", target);
    CheckImage(w.inside, "warped inside", target);
    torch::Tensor per_pixel = torch::zeros_like(target);
    if (beta > 0.0) {
      // (1 - SSIM) / 2 in [0, 1]; the clamp drops rounding just past SSIM = 1
      // as the solver's max(1 - SSIM, 0) does.
      per_pixel =
          per_pixel +
          beta * ((1.0 - Ssim3x3(target, w.image)) / 2.0).clamp(0.0, 1.0);
    }
    if (beta < 1.0) {
      per_pixel = per_pixel + (1.0 - beta) * torch::abs(target - w.image);
    }
    const torch::Tensor seen = mask * w.inside.detach();
    weighted = weighted + (seen * per_pixel).sum();
    weight = weight + seen.sum();
  }

  // Eq. 16 on the paper's normalized elevation E = φ / aperture + 1/2, the
  // network's sigmoid output and the solver's unit (smoothness_cost.h); the
  // offset cancels in the differences.
  const double aperture_rad = 2.0 * max_elevation_rad;
  const torch::Tensor e = elevation_rad / aperture_rad;
  const torch::Tensor steps = EdgeAwareStepSum(e, target, mask, /*dim=*/2) +
                              EdgeAwareStepSum(e, target, mask, /*dim=*/3);

  SelfSupervisedLossTerms terms;
  terms.reconstruction = weighted / weight.clamp_min(kMinWeight);
  terms.smoothness = steps / mask.sum().clamp_min(kMinWeight);
  terms.total = options.lambda_r * terms.reconstruction +
                options.lambda_s * terms.smoothness;
  return terms;
}

}  // namespace fls3d
