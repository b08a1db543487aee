// All data terms of one target pixel in one residual block: for each source
// s, the robust-L1 photometric residual (1 - β) and the SSIM residual β of
// the pixel's constant-elevation 3x3 window (Eq. 15), from the WarpCache.
// One block per pixel instead of one per term and source cuts the solver's
// residual blocks about threefold (Ceres's per-block overhead dominated the
// evaluation); the L1 is folded into the residual (robust_l1.h), as a block
// can hold only one ceres::LossFunction.
//
// Residuals: 2 per source, [photometric_s, ssim_s], s = 0..S-1, and with
// Weights::reweighted one more, the photometric terms' constant parts
// √(Σ_s f₀²) (no derivative); a source that does not see the pixel, or a
// pixel without a complete window, contributes zero residuals with zero
// derivatives.
#ifndef FLS3D_SOLVER_PIXEL_DATA_COST_H_
#define FLS3D_SOLVER_PIXEL_DATA_COST_H_

#include <ceres/cost_function.h>

#include <array>
#include <vector>

#include "solver/robust_l1.h"
#include "solver/warp_cache.h"

namespace fls3d {

class PixelDataCost : public ceres::CostFunction {
 public:
  struct Weights {
    double photometric = 0.0;  // w of the robust L1, e.g. λ_r (1 - β) / k
    double photometric_scale = 0.01;  // [intensity], > 0
    double ssim = 0.0;                // w of sqrt(w (1 - SSIM) + ε²)
    // The photometric L1 in the reweighted form of robust_l1.h (for the
    // solver's steps): one more residual, last, holds the constant parts.
    bool reweighted = false;
    // With `reweighted`, when set and true: the exact form's rows in the
    // same layout (RobustL1Rows; the constant row 0), for a linearization
    // (the motion posterior). Not owned; nullptr = never.
    const bool* linearize_exact = nullptr;

    // A photometric error e's residual in the form these weights choose
    // (the exact one, or the reweighted f₁, linearized exactly while
    // *linearize_exact); `constant` gets the reweighted form's f₀, else 0.
    // PixelDataCost and MotionDataCost share it.
    template <typename T>
    T PhotometricResidual(const T& e, double* constant) const {
      if (!reweighted) {
        *constant = 0.0;
        return RobustL1Residual(e, photometric, photometric_scale);
      }
      return RobustL1Rows(e, photometric, photometric_scale,
                          linearize_exact != nullptr && *linearize_exact,
                          constant);
    }
  };

  // `pixel`: index into the cache's pixel list; `seen`: the sources seeing
  // the pixel (k of them); `window`: its EnableWindows index, or -1 for no
  // SSIM term, and `window_target` the window's nine target intensities
  // (row-major, centre m = 4). The cache must have the windows enabled and
  // outlive the cost.
  PixelDataCost(const WarpCache* cache, int pixel, std::vector<int> seen,
                double target_intensity, int window,
                const std::array<double, 9>& window_target,
                const Weights& weights);

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The pixel's share of the photometric and SSIM costs (the latter without
  // the constant ε²/2 per residual) at the cache's current values.
  void TermCosts(double* photometric, double* ssim) const;

 private:
  // Evaluate's rows with T = ceres::Jet<double, 1> (seeded with the cache's
  // dĨ/dφ; `jacobian` gets the derivatives) or T = double (residuals only,
  // `jacobian` null: Ceres's cost-only evaluation at each step's candidate,
  // half of all calls). Both compute the same values in the same order.
  template <typename T>
  void EvaluateRows(double* residuals, double* jacobian) const;

  const WarpCache* cache_;
  int pixel_;
  std::vector<int> seen_;
  int window_;
  double target_intensity_;
  std::array<double, 9> window_target_;
  Weights weights_;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_PIXEL_DATA_COST_H_
