#include "solver/motion_data_cost.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>

#include "solver/motion_block.h"
#include "solver/motion_warp.h"
#include "solver/ssim_cost.h"

namespace fls3d {

MotionDataCost::MotionDataCost(const WarpCache* cache, int pixel,
                               std::vector<int> seen, double target_intensity,
                               int window,
                               const std::array<double, 9>& window_target,
                               const PixelDataCost::Weights& weights)
    : cache_(cache),
      pixel_(pixel),
      seen_(std::move(seen)),
      window_(window),
      target_intensity_(target_intensity),
      window_target_(window_target),
      weights_(weights) {
  set_num_residuals(2 * cache_->num_sources() + (weights.reweighted ? 1 : 0));
  mutable_parameter_block_sizes()->push_back(1);
  for (size_t k = 0; k < seen_.size(); ++k) {
    mutable_parameter_block_sizes()->push_back(7);
  }
}

bool MotionDataCost::Evaluate(double const* const* parameters,
                              double* residuals, double** jacobians) const {
  const int n = num_residuals();
  std::fill(residuals, residuals + n, 0.0);
  if (jacobians != nullptr) {
    if (jacobians[0] != nullptr) std::fill(jacobians[0], jacobians[0] + n, 0.0);
    for (size_t k = 0; k < seen_.size(); ++k) {
      if (jacobians[1 + k] != nullptr)
        std::fill(jacobians[1 + k], jacobians[1 + k] + 7 * n, 0.0);
    }
  }
  // Residual r with its derivatives [φ, ξ] to the Jacobians of row `row`.
  auto store = [&](int row, int seen_index, const MotionJet& r) {
    residuals[row] = r.a;
    if (jacobians == nullptr) return;
    if (jacobians[0] != nullptr) jacobians[0][row] = r.v[0];
    double* motion = jacobians[1 + seen_index];
    if (motion == nullptr) return;
    // J_ambient = J_ξ M (motion_block.h).
    double m[42];
    AmbientFromMotion(parameters[1 + seen_index], m);
    for (int c = 0; c < 7; ++c) {
      double sum = 0.0;
      for (int k = 0; k < 6; ++k) sum += r.v[1 + k] * m[k * 7 + c];
      motion[row * 7 + c] = sum;
    }
  };
  double constant_squares = 0.0;
  for (size_t si = 0; si < seen_.size(); ++si) {
    const int s = seen_[si];
    if (weights_.photometric > 0.0) {
      const int slot = cache_->Slot(pixel_, s);
      MotionJet e(target_intensity_ - cache_->intensity(slot));
      e.v[0] = -cache_->derivative(slot);
      const double* d = cache_->motion_derivative(slot);
      for (int k = 0; k < 6; ++k) e.v[1 + k] = -d[k];
      double constant;
      store(2 * s, static_cast<int>(si),
            weights_.PhotometricResidual(e, &constant));
      constant_squares += constant * constant;
    }
    if (window_ >= 0 && weights_.ssim > 0.0) {
      const int first = cache_->WindowSlot(window_, s, 0);
      MotionJet warped[9];
      for (int m = 0; m < 9; ++m) {
        warped[m] = MotionJet(cache_->window_intensity(first + m));
        warped[m].v[0] = cache_->window_derivative(first + m);
        const double* d = cache_->motion_derivative(
            cache_->Slot(cache_->window_pixel(window_, m), s));
        for (int k = 0; k < 6; ++k) warped[m].v[1 + k] = d[k];
      }
      store(2 * s + 1, static_cast<int>(si),
            SsimCost::Residual(window_target_.data(), warped, weights_.ssim));
    }
  }
  if (weights_.reweighted) residuals[n - 1] = std::sqrt(constant_squares);
  return true;
}

void MotionDataCost::TermCosts(double* photometric, double* ssim) const {
  std::vector<double> r(num_residuals());
  Evaluate(nullptr, r.data(), nullptr);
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
