// The SSIM part of the paper's Eq. 15 for one 3x3 window of the target and
// one source: cost = w (1 - SSIM(I_t, Ĩ_t)) / 2, where Ĩ_t is the source
// warped with the window's nine elevations.
//
// Least-squares form: the residual is r = sqrt(w (1 - SSIM) + ε²), so that
// Ceres's ½ r² equals the cost plus the constant ε²/2; ε = 1e-3 keeps the
// Jacobian finite at a perfect match (SSIM = 1).
#ifndef FLS3D_SOLVER_SSIM_COST_H_
#define FLS3D_SOLVER_SSIM_COST_H_

#include <ceres/autodiff_cost_function.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "solver/inverse_warp.h"
#include "solver/ssim.h"

namespace fls3d {

struct SsimCost {
  static constexpr double kEpsilon = 1e-3;

  // `rows`/`cols` are the window's nine target pixels in row-major order and
  // `target` their intensities; `weight` is w.
  SsimCost(const InverseWarp* warp, const Image* source,
           const std::array<int, 9>& rows, const std::array<int, 9>& cols,
           const std::array<double, 9>& target, double weight)
      : warp(warp),
        source(source),
        rows(rows),
        cols(cols),
        target(target),
        weight(weight) {}

  // The residual of nine warped intensities against the target window: the
  // one home of this formula, shared with the cached twins (warp_cache.h).
  template <typename T>
  static T Residual(const double* target, const T* warped, double weight) {
    using std::max;
    using std::sqrt;
    const T dissimilarity = max(T(1.0) - Ssim(target, warped, 9), T(0.0));
    return sqrt(T(weight) * dissimilarity + T(kEpsilon * kEpsilon));
  }

  template <typename T>
  bool operator()(const T* const e0, const T* const e1, const T* const e2,
                  const T* const e3, const T* const e4, const T* const e5,
                  const T* const e6, const T* const e7, const T* const e8,
                  T* residual) const {
    const T* elevations[9] = {e0, e1, e2, e3, e4, e5, e6, e7, e8};
    T warped[9];
    for (int k = 0; k < 9; ++k) {
      warp->WarpAndSample(*source, rows[k], cols[k], elevations[k][0],
                          &warped[k]);
    }
    residual[0] = Residual(target.data(), warped, weight);
    return true;
  }

  static ceres::CostFunction* Create(const InverseWarp* warp,
                                     const Image* source,
                                     const std::array<int, 9>& rows,
                                     const std::array<int, 9>& cols,
                                     const std::array<double, 9>& target,
                                     double weight) {
    return new ceres::AutoDiffCostFunction<SsimCost, 1, 1, 1, 1, 1, 1, 1, 1, 1,
                                           1>(
        new SsimCost(warp, source, rows, cols, target, weight));
  }

  const InverseWarp* warp;
  const Image* source;
  std::array<int, 9> rows;
  std::array<int, 9> cols;
  std::array<double, 9> target;
  double weight;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SSIM_COST_H_
