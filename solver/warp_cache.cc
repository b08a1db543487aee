#include "solver/warp_cache.h"

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>

#include "solver/ssim_cost.h"
#include "util/thread_pool.h"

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
      raw_intensity_(pixels_.size() * num_sources_, 0.0),
      inside_(pixels_.size() * num_sources_, 0) {}

void WarpCache::RecordSourceElevations(bool on) {
  record_source_elevations_ = on;
  if (on) source_elevation_rad_.assign(pixels_.size() * num_sources_, 0.0f);
}

void WarpCache::EnableWindows(const std::vector<std::array<int, 9>>& windows) {
  windows_ = windows;
  window_intensity_.assign(windows_.size() * num_sources_ * 9, 0.0);
  window_derivative_.assign(window_intensity_.size(), 0.0);
}

void WarpCache::SetCompensation(int bands, int rows, std::vector<double> gain,
                                std::vector<double> bias) {
  bands_ = bands;
  rows_ = rows;
  gain_ = std::move(gain);
  bias_ = std::move(bias);
  Update();
}

void WarpCache::Compensation(int row, int source, double* gain,
                             double* bias) const {
  *gain = 1.0;
  *bias = 0.0;
  if (gain_.empty()) return;
  const int band = std::min(bands_ - 1, row * bands_ / rows_);
  *gain = gain_[band * num_sources_ + source];
  *bias = bias_[band * num_sources_ + source];
}

double WarpCache::compensated_intensity(int slot) const {
  double a, b;
  Compensation(pixels_[slot / num_sources_].row, slot % num_sources_, &a, &b);
  return a * raw_intensity_[slot] + b;
}

void WarpCache::SetPhotometricModel(std::vector<double> gain,
                                    const BeamPattern& beam) {
  slot_gain_ = std::move(gain);
  beam_ = beam;
}

void WarpCache::PrepareForEvaluation(bool /*evaluate_jacobians*/,
                                     bool new_evaluation_point) {
  // Derivatives come with the values at no extra warp, so both are always
  // computed; an old point needs nothing.
  if (!new_evaluation_point) return;
  using Jet = ceres::Jet<double, 1>;
  const int n = static_cast<int>(pixels_.size());
  const int num_windows = static_cast<int>(windows_.size());
  if (motion_enabled()) UpdateMotionWarps();
  auto warp_pixels = [&](int begin, int end) {
    for (int k = begin; k < end; ++k) {
      if (motion_enabled()) {
        WarpPixelWithMotion(k);
        continue;
      }
      const Jet phi(*pixels_[k].elevation_rad, 0);
      for (int s = 0; s < num_sources_; ++s) {
        Jet value;
        WarpedPixel<Jet> warped;
        // The source elevation only for the beam term and its fit (its
        // atan2 costs).
        const bool elevation = !beam_.identity() || record_source_elevations_;
        inside_[Slot(k, s)] = (*warps_)[s].WarpAndSample(
            *(*sources_)[s], pixels_[k].row, pixels_[k].col, phi, &value,
            elevation ? &warped : nullptr);
        if (record_source_elevations_) {
          source_elevation_rad_[Slot(k, s)] =
              static_cast<float>(warped.elevation_rad.a);
        }
        raw_intensity_[Slot(k, s)] = value.a;
        if (!beam_.identity()) {
          value *= beam_.Ratio(phi, warped.elevation_rad);
        }
        double a, b;
        Compensation(pixels_[k].row, s, &a, &b);
        if (!slot_gain_.empty()) {
          a *= slot_gain_[Slot(k, s)];
          b *= slot_gain_[Slot(k, s)];
        }
        intensity_[Slot(k, s)] = a * value.a + b;
        derivative_[Slot(k, s)] = a * value.v[0];
      }
    }
  };
  // Windows from the pixels' cached warps (EnableWindows): after all pixels.
  auto expand_windows = [&](int begin, int end) {
    for (int w = begin; w < end; ++w) {
      const std::array<int, 9>& window = windows_[w];
      const double centre_phi = *pixels_[window[4]].elevation_rad;
      for (int s = 0; s < num_sources_; ++s) {
        for (int m = 0; m < 9; ++m) {
          const int q = window[m];
          const double step = centre_phi - *pixels_[q].elevation_rad;
          window_intensity_[WindowSlot(w, s, m)] =
              intensity_[Slot(q, s)] + derivative_[Slot(q, s)] * step;
          window_derivative_[WindowSlot(w, s, m)] = derivative_[Slot(q, s)];
        }
      }
    }
  };
  // Chunks of pixels on the shared pool: no thread starts per evaluation.
  auto parallel = [&](int total, const auto& body) {
    constexpr int kChunk = 512;
    const int chunks = (total + kChunk - 1) / kChunk;
    ParallelFor(chunks, num_threads_, [&](int c) {
      body(c * kChunk, std::min(total, (c + 1) * kChunk));
    });
  };
  parallel(n, warp_pixels);
  parallel(num_windows, expand_windows);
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
  const Jet r = SsimCost::Residual(target_.data(), warped, weight_);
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
