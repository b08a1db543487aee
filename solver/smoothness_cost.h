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

#include <cmath>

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

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SMOOTHNESS_COST_H_
