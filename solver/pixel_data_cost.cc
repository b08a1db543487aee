#include "solver/pixel_data_cost.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "solver/scalar.h"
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

namespace {

// A sample value with its derivative in φ, as T: the value alone for double.
template <typename T>
T Sample(double value, double derivative);

template <>
double Sample<double>(double value, double /*derivative*/) {
  return value;
}

template <>
ceres::Jet<double, 1> Sample<ceres::Jet<double, 1>>(double value,
                                                    double derivative) {
  ceres::Jet<double, 1> sample(value, 0);
  sample.v[0] = derivative;
  return sample;
}

double Derivative(const ceres::Jet<double, 1>& x) { return x.v[0]; }
double Derivative(double /*x*/) { return 0.0; }

}  // namespace

bool PixelDataCost::Evaluate(double const* const* /*parameters*/,
                             double* residuals, double** jacobians) const {
  double* jacobian =
      jacobians != nullptr && jacobians[0] != nullptr ? jacobians[0] : nullptr;
  if (jacobian != nullptr) {
    EvaluateRows<ceres::Jet<double, 1>>(residuals, jacobian);
  } else {
    EvaluateRows<double>(residuals, nullptr);
  }
  return true;
}

template <typename T>
void PixelDataCost::EvaluateRows(double* residuals, double* jacobian) const {
  const int n = num_residuals();
  std::fill(residuals, residuals + n, 0.0);
  if (jacobian != nullptr) std::fill(jacobian, jacobian + n, 0.0);
  double constant_squares = 0.0;
  for (const int s : seen_) {
    if (weights_.photometric > 0.0) {
      const int slot = cache_->Slot(pixel_, s);
      const T e = Sample<T>(target_intensity_ - cache_->intensity(slot),
                            -cache_->derivative(slot));
      double constant;
      const T f = weights_.PhotometricResidual(e, &constant);
      constant_squares += constant * constant;
      residuals[2 * s] = ScalarValue(f);
      if (jacobian != nullptr) jacobian[2 * s] = Derivative(f);
    }
    if (window_ >= 0 && weights_.ssim > 0.0) {
      // One parameter: the derivative in φ_c is the directional derivative
      // of the SSIM residual along the samples' dĨ/dφ_c, which a
      // one-dimensional Jet seeded with them gives directly.
      const int first = cache_->WindowSlot(window_, s, 0);
      T warped[9];
      for (int m = 0; m < 9; ++m) {
        warped[m] = Sample<T>(cache_->window_intensity(first + m),
                              cache_->window_derivative(first + m));
      }
      const T r =
          SsimCost::Residual(window_target_.data(), warped, weights_.ssim);
      residuals[2 * s + 1] = ScalarValue(r);
      if (jacobian != nullptr) jacobian[2 * s + 1] = Derivative(r);
    }
  }
  if (weights_.reweighted) residuals[n - 1] = std::sqrt(constant_squares);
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
