#include "solver/pixel_data_cost.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "solver/ssim_cost.h"

namespace fls3d {

PixelDataCost::PixelDataCost(const WarpCache* cache, int pixel,
                             std::vector<int> seen, double target_intensity,
                             int window,
                             const std::array<double, 9>& window_target,
                             const Weights& weights)
    : cache_(cache),
      pixel_(pixel),
      seen_(std::move(seen)),
      window_(window),
      target_intensity_(target_intensity),
      window_target_(window_target),
      weights_(weights) {
  set_num_residuals(2 * cache_->num_sources() + (weights.reweighted ? 1 : 0));
  mutable_parameter_block_sizes()->push_back(1);
}

bool PixelDataCost::Evaluate(double const* const* /*parameters*/,
                             double* residuals, double** jacobians) const {
  const int n = num_residuals();
  std::fill(residuals, residuals + n, 0.0);
  double* jacobian =
      jacobians != nullptr && jacobians[0] != nullptr ? jacobians[0] : nullptr;
  if (jacobian != nullptr) std::fill(jacobian, jacobian + n, 0.0);
  using Jet1 = ceres::Jet<double, 1>;
  double constant_squares = 0.0;
  for (const int s : seen_) {
    if (weights_.photometric > 0.0) {
      const int slot = cache_->Slot(pixel_, s);
      Jet1 e(target_intensity_ - cache_->intensity(slot), 0);
      e.v[0] = -cache_->derivative(slot);
      double constant;
      const Jet1 f = weights_.PhotometricResidual(e, &constant);
      constant_squares += constant * constant;
      residuals[2 * s] = f.a;
      if (jacobian != nullptr) jacobian[2 * s] = f.v[0];
    }
    if (window_ >= 0 && weights_.ssim > 0.0) {
      // One parameter: the derivative in φ_c is the directional derivative
      // of the SSIM residual along the samples' dĨ/dφ_c, which a
      // one-dimensional Jet seeded with them gives directly.
      const int first = cache_->WindowSlot(window_, s, 0);
      Jet1 warped[9];
      for (int m = 0; m < 9; ++m) {
        warped[m] = Jet1(cache_->window_intensity(first + m), 0);
        warped[m].v[0] = cache_->window_derivative(first + m);
      }
      const Jet1 r =
          SsimCost::Residual(window_target_.data(), warped, weights_.ssim);
      residuals[2 * s + 1] = r.a;
      if (jacobian != nullptr) jacobian[2 * s + 1] = r.v[0];
    }
  }
  if (weights_.reweighted) residuals[n - 1] = std::sqrt(constant_squares);
  return true;
}

void PixelDataCost::TermCosts(double* photometric, double* ssim) const {
  std::vector<double> r(num_residuals());
  double const* parameters[] = {nullptr};
  Evaluate(parameters, r.data(), nullptr);
  *photometric = 0.0;
  *ssim = 0.0;
  if (weights_.reweighted) *photometric += 0.5 * r.back() * r.back();
  for (const int s : seen_) {
    *photometric += 0.5 * r[2 * s] * r[2 * s];
    if (window_ >= 0 && weights_.ssim > 0.0) {
      *ssim += 0.5 * r[2 * s + 1] * r[2 * s + 1] -
               0.5 * SsimCost::kEpsilon * SsimCost::kEpsilon;
    }
  }
}

}  // namespace fls3d
