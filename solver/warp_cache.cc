#include "solver/warp_cache.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <thread>

#include "solver/ssim.h"
#include "solver/ssim_cost.h"

namespace fls3d {

WarpCache::WarpCache(const std::vector<InverseWarp>* warps,
                     const std::vector<const Image*>* sources,
                     std::vector<Pixel> pixels, int num_threads)
    : warps_(warps),
      sources_(sources),
      pixels_(std::move(pixels)),
      num_sources_(static_cast<int>(warps->size())),
      num_threads_(std::max(1, num_threads)),
      intensity_(pixels_.size() * num_sources_, 0.0),
      derivative_(pixels_.size() * num_sources_, 0.0),
      raw_intensity_(pixels_.size() * num_sources_, 0.0) {}

void WarpCache::SetCompensation(int bands, int rows, std::vector<double> gain,
                                std::vector<double> bias) {
  bands_ = bands;
  rows_ = rows;
  gain_ = std::move(gain);
  bias_ = std::move(bias);
  Update();
}

void WarpCache::PrepareForEvaluation(bool /*evaluate_jacobians*/,
                                     bool new_evaluation_point) {
  // Derivatives come with the values at no extra warp, so both are always
  // computed; an old point needs nothing.
  if (!new_evaluation_point) return;
  using Jet = ceres::Jet<double, 1>;
  const int n = static_cast<int>(pixels_.size());
  auto work = [&](int begin, int end) {
    for (int p = begin; p < end; ++p) {
      const Jet phi(*pixels_[p].elevation_rad, 0);
      for (int s = 0; s < num_sources_; ++s) {
        Jet value;
        (*warps_)[s].WarpAndSample(*(*sources_)[s], pixels_[p].row,
                                   pixels_[p].col, phi, &value);
        double a = 1.0, b = 0.0;
        if (!gain_.empty()) {
          const int band =
              std::min(bands_ - 1, pixels_[p].row * bands_ / rows_);
          a = gain_[band * num_sources_ + s];
          b = bias_[band * num_sources_ + s];
        }
        raw_intensity_[Slot(p, s)] = value.a;
        intensity_[Slot(p, s)] = a * value.a + b;
        derivative_[Slot(p, s)] = a * value.v[0];
      }
    }
  };
  std::vector<std::thread> threads;
  const int chunk = (n + num_threads_ - 1) / num_threads_;
  for (int t = 1; t < num_threads_; ++t) {
    threads.emplace_back(work, std::min(n, t * chunk),
                         std::min(n, (t + 1) * chunk));
  }
  work(0, std::min(n, chunk));
  for (std::thread& thread : threads) thread.join();
}

bool CachedPhotometricCost::Evaluate(double const* const* /*parameters*/,
                                     double* residuals,
                                     double** jacobians) const {
  residuals[0] = target_intensity_ - cache_->intensity(slot_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    jacobians[0][0] = -cache_->derivative(slot_);
  }
  return true;
}

bool CachedSsimCost::Evaluate(double const* const* /*parameters*/,
                              double* residuals, double** jacobians) const {
  using Jet = ceres::Jet<double, 9>;
  Jet warped[9];
  for (int m = 0; m < 9; ++m) warped[m] = Jet(cache_->intensity(slots_[m]), m);
  const Jet dissimilarity =
      std::max(Jet(1.0) - Ssim(target_.data(), warped, 9), Jet(0.0));
  const double eps = SsimCost::kEpsilon;
  const Jet r = sqrt(Jet(weight_) * dissimilarity + Jet(eps * eps));
  residuals[0] = r.a;
  if (jacobians != nullptr) {
    for (int m = 0; m < 9; ++m) {
      if (jacobians[m] != nullptr) {
        jacobians[m][0] = r.v[m] * cache_->derivative(slots_[m]);
      }
    }
  }
  return true;
}

}  // namespace fls3d
