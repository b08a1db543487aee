// The warp of every solved pixel into every source, computed once per
// evaluation point (a ceres::EvaluationCallback) instead of once per residual
// block that touches the pixel: a pixel sits in one photometric block and up
// to nine SSIM blocks per source. The cache holds the warped intensity
// Ĩ_s(p) and its derivative dĨ_s/dφ_p, from the same Jet-differentiated warp
// and sampler as PhotometricCost (solver/inverse_warp.h).
//
// The cached costs below are the twins of PhotometricCost and SsimCost; their
// residuals and Jacobians equal the autodiff ones (warp_cache_test.cc).
#ifndef FLS3D_SOLVER_WARP_CACHE_H_
#define FLS3D_SOLVER_WARP_CACHE_H_

#include <ceres/evaluation_callback.h>
#include <ceres/sized_cost_function.h>

#include <array>
#include <cstdint>
#include <vector>

#include "solver/gain_field.h"
#include "solver/inverse_warp.h"

namespace fls3d {

class WarpCache : public ceres::EvaluationCallback {
 public:
  struct Pixel {
    int row;
    int col;
    const double* elevation_rad;  // the parameter block
  };

  // `warps` and `sources` (same length) and the parameter blocks must
  // outlive the cache.
  WarpCache(const std::vector<InverseWarp>* warps,
            const std::vector<const Image*>* sources, std::vector<Pixel> pixels,
            int num_threads);

  // Also cache, for windows of nine pixels (indices into the constructor's
  // list, row-major 3x3, centre m = 4), the window warped with the centre's
  // elevation φ_c (the locally constant-elevation window of the SSIM term,
  // elevation_solver.h). Each sample is the first-order expansion of the
  // pixel's own cached warp, Ĩ(q, φ_c) ≈ Ĩ(q, φ_q) + dĨ/dφ(q) (φ_c - φ_q):
  // no extra warps, and exact when the nine elevations are equal; the
  // neglected term is second order in the elevation step between
  // neighbours (~1e-3 rad on smooth seabeds).
  void EnableWindows(const std::vector<std::array<int, 9>>& windows);
  // Window sample m (row-major 3x3) of window `window` (index into the
  // EnableWindows list) from `source`: intensity and d/dφ of the centre.
  int WindowSlot(int window, int source, int m) const {
    return (window * num_sources_ + source) * 9 + m;
  }
  double window_intensity(int slot) const { return window_intensity_[slot]; }
  double window_derivative(int slot) const { return window_derivative_[slot]; }

  // Motion refinement (motion_block.h): from now on the warps follow the
  // given motion blocks (one per source, 7 doubles each, outliving the
  // cache), re-read at every new evaluation point, and the cache also holds
  // dĨ/dξ, ξ = (ω, δt) (warp_cache_motion.cc).
  void EnableMotion(std::vector<const double*> motion_blocks);
  bool motion_enabled() const { return !motion_blocks_.empty(); }
  // dĨ_s(p)/dξ at a slot: 6 values.
  const double* motion_derivative(int slot) const {
    return &motion_derivative_[static_cast<size_t>(slot) * 6];
  }
  // The pixel (index into the constructor's list) of window sample m.
  int window_pixel(int window, int m) const { return windows_[window][m]; }

  void PrepareForEvaluation(bool evaluate_jacobians,
                            bool new_evaluation_point) override;
  // Fills the cache now (e.g. before Problem::Evaluate outside a solve).
  void Update() { PrepareForEvaluation(true, true); }

  // Cache slot of pixel `pixel` (index into the constructor's list) seen
  // from source `source`.
  int Slot(int pixel, int source) const {
    return pixel * num_sources_ + source;
  }
  // The (compensated) warped intensity and its derivative in φ.
  double intensity(int slot) const { return intensity_[slot]; }
  double derivative(int slot) const { return derivative_[slot]; }
  // The warped intensity before compensation.
  double raw_intensity(int slot) const { return raw_intensity_[slot]; }
  // The warped intensity with the compensation, before the photometric
  // model (what that model's gains multiply).
  double compensated_intensity(int slot) const;
  // Whether the slot's warp fell inside the source fan at the last
  // evaluation (not on the motion refinement's path).
  bool inside(int slot) const { return inside_[slot] != 0; }
  // With RecordSourceElevations(true) before an evaluation: the point's
  // elevation in the source frame [rad] at that evaluation (what the beam
  // term's fit needs; an atan2 per slot, so off by default).
  void RecordSourceElevations(bool on);
  double source_elevation_rad(int slot) const {
    return source_elevation_rad_[slot];
  }
  const Pixel& pixel(int index) const { return pixels_[index]; }
  int num_pixels() const { return static_cast<int>(pixels_.size()); }
  int num_sources() const { return num_sources_; }

  // Photometric compensation (elevation_solver.h): from now on the cache
  // holds a Ĩ + b, with (a, b) = (gain, bias)[band * sources + source] for
  // the pixel's band of target rows, band = row * bands / rows. Refreshes
  // the cached values.
  void SetCompensation(int bands, int rows, std::vector<double> gain,
                       std::vector<double> bias);
  // The photometric model's gain per slot and its vertical beam pattern
  // (solver/gain_field.h), applied on top of the compensation: the warped
  // intensity times a (Slot-indexed) g · b(φ_t) / b(φ_s) (empty g = 1),
  // φ_s the point's elevation in the source, and its derivative in φ with
  // that of the ratio (φ_s moves with φ_t). Not applied on the motion
  // refinement's path (warp_cache_motion.cc): there the beam is the
  // identity. The cached values are refreshed at the next evaluation or
  // Update(), not here: a Ceres solve evaluates anew first anyway.
  void SetPhotometricModel(std::vector<double> gain, const BeamPattern& beam);
  const BeamPattern& beam() const { return beam_; }

 private:
  const std::vector<InverseWarp>* warps_;
  const std::vector<const Image*>* sources_;
  std::vector<Pixel> pixels_;
  int num_sources_;
  int num_threads_;
  std::vector<double> intensity_;
  std::vector<double> derivative_;
  std::vector<double> raw_intensity_;
  std::vector<uint8_t> inside_;
  bool record_source_elevations_ = false;
  std::vector<float> source_elevation_rad_;
  std::vector<std::array<int, 9>> windows_;
  std::vector<double> window_intensity_;
  std::vector<double> window_derivative_;
  int bands_ = 1;
  int rows_ = 1;
  std::vector<double> gain_;  // empty = no compensation
  std::vector<double> bias_;
  // The compensation's (gain, bias) of source `source` at a target row:
  // (1, 0) without compensation.
  void Compensation(int row, int source, double* gain, double* bias) const;
  // Motion refinement: the warps at the blocks' current values.
  void UpdateMotionWarps();
  void WarpPixelWithMotion(int k);
  std::vector<const double*> motion_blocks_;
  std::vector<InverseWarp> motion_warps_;
  std::vector<double> motion_derivative_;
  std::vector<double> slot_gain_;  // empty = no photometric model
  BeamPattern beam_;               // identity = no beam term
};

// PhotometricCost's twin: e = I_t(p) - Ĩ_s(p), de/dφ_p = -dĨ_s/dφ_p.
class CachedPhotometricCost : public ceres::SizedCostFunction<1, 1> {
 public:
  CachedPhotometricCost(const WarpCache* cache, int slot,
                        double target_intensity)
      : cache_(cache), slot_(slot), target_intensity_(target_intensity) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const WarpCache* cache_;
  int slot_;
  double target_intensity_;
};

// SsimCost's twin: the same residual sqrt(w (1 - SSIM) + ε²) of the nine
// cached warped intensities; the SSIM formula is differentiated with Jets in
// the intensities and chained with the cached dĨ/dφ.
class CachedSsimCost
    : public ceres::SizedCostFunction<1, 1, 1, 1, 1, 1, 1, 1, 1, 1> {
 public:
  CachedSsimCost(const WarpCache* cache, const std::array<int, 9>& slots,
                 const std::array<double, 9>& target, double weight)
      : cache_(cache), slots_(slots), target_(target), weight_(weight) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const WarpCache* cache_;
  std::array<int, 9> slots_;
  std::array<double, 9> target_;
  double weight_;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_WARP_CACHE_H_
