// The edge-aware smoothness of the paper's Eq. 16 between two neighbouring
// target pixels a, b (along range or azimuth), on the normalized elevation
// E = φ / aperture + 1/2 (see elevation_solver.h):
//   |E_a - E_b| exp(-|I_a - I_b|).
// The residual is the weighted difference
//   r = exp(-|I_a - I_b|) (φ_a - φ_b) / aperture;
// the solver applies the L1 norm as a robust loss (SoftLOneLoss) scaled by
// λ_s, so the cost is λ_s |r| above the loss scale.
#ifndef FLS3D_SOLVER_SMOOTHNESS_COST_H_
#define FLS3D_SOLVER_SMOOTHNESS_COST_H_

#include <ceres/autodiff_cost_function.h>

#include <array>
#include <cmath>

#include "solver/robust_l1.h"

namespace fls3d {

struct SmoothnessCost {
  // `edge_weight` = EdgeWeight(I_a, I_b) / aperture [1/rad].
  explicit SmoothnessCost(double edge_weight) : edge_weight(edge_weight) {}

  // exp(-|∂I|) for the intensity step between the two pixels.
  static double EdgeWeight(double intensity_a, double intensity_b) {
    return std::exp(-std::abs(intensity_a - intensity_b));
  }

  template <typename T>
  bool operator()(const T* const elevation_a, const T* const elevation_b,
                  T* residual) const {
    residual[0] = T(edge_weight) * (elevation_a[0] - elevation_b[0]);
    return true;
  }

  static ceres::CostFunction* Create(double edge_weight) {
    return new ceres::AutoDiffCostFunction<SmoothnessCost, 1, 1, 1>(
        new SmoothnessCost(edge_weight));
  }

  double edge_weight;
};

// The smoothness of one pixel p towards its N = 1 or 2 solved forward
// neighbours (the next pixel in range and in azimuth), with the L1 folded
// into the residuals (robust_l1.h) so that one block serves a pixel:
// residual k is the robust L1 of edge_weight_k (φ_p - φ_k), weight λ_s.
template <int N>
struct SmoothnessStencilCost {
  static_assert(N == 1 || N == 2, "a pixel has 1 or 2 forward neighbours");

  SmoothnessStencilCost(const std::array<double, N>& edge_weight,
                        double lambda_s, double scale)
      : edge_weight(edge_weight), lambda_s(lambda_s), scale(scale) {}

  template <typename T>
  bool operator()(const T* p, const T* a, T* residual) const {
    const T* neighbours[] = {a};
    return Residuals(p, neighbours, residual);
  }
  template <typename T>
  bool operator()(const T* p, const T* a, const T* b, T* residual) const {
    const T* neighbours[] = {a, b};
    return Residuals(p, neighbours, residual);
  }
  template <typename T>
  bool Residuals(const T* p, const T* const* neighbours, T* residual) const {
    for (int k = 0; k < N; ++k) {
      residual[k] = RobustL1Residual(
          T(edge_weight[k]) * (p[0] - neighbours[k][0]), lambda_s, scale);
    }
    return true;
  }

  static ceres::CostFunction* Create(const std::array<double, N>& edge_weight,
                                     double lambda_s, double scale) {
    auto* functor = new SmoothnessStencilCost(edge_weight, lambda_s, scale);
    if constexpr (N == 1) {
      return new ceres::AutoDiffCostFunction<SmoothnessStencilCost, 1, 1, 1>(
          functor);
    } else {
      return new ceres::AutoDiffCostFunction<SmoothnessStencilCost, 2, 1, 1, 1>(
          functor);
    }
  }

  std::array<double, N> edge_weight;  // EdgeWeight(...) / aperture [1/rad]
  double lambda_s;                    // λ_s
  double scale;                       // loss scale [aperture fraction]
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SMOOTHNESS_COST_H_
