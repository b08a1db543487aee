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

// The same edge with the L1 folded into the residual (robust_l1.h), for the
// per-pixel layout: residual = the robust L1 of edge_weight (φ_a - φ_b),
// weight λ_s. One block per edge, not one per pixel for both its forward
// edges: a block over (p, next in range, next in azimuth) would couple the
// two neighbours in JᵀJ, a 7-point stencil whose Cholesky factor costs 40%
// more than the 5-point one of separate edges (docs/speed.md).
struct SmoothnessEdgeCost {
  SmoothnessEdgeCost(double edge_weight, double lambda_s, double scale)
      : edge_weight(edge_weight), lambda_s(lambda_s), scale(scale) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    residual[0] =
        RobustL1Residual(T(edge_weight) * (a[0] - b[0]), lambda_s, scale);
    return true;
  }

  // `reweighted`: the reweighted form of robust_l1.h for the solver's steps
  // (two residuals), else the exact one. `linearize_exact` (reweighted only,
  // not owned): while true, the exact form in the same two rows.
  static ceres::CostFunction* Create(double edge_weight, double lambda_s,
                                     double scale, bool reweighted = false,
                                     const bool* linearize_exact = nullptr);

  double edge_weight;  // EdgeWeight(...) / aperture [1/rad]
  double lambda_s;     // λ_s
  double scale;        // loss scale [aperture fraction]
};

// The same edge in the reweighted form (RobustL1Split): residuals
// [f₁, f₀], the same cost; [f, 0] while *linearize_exact (RobustL1Rows).
struct SmoothnessEdgeSplitCost {
  SmoothnessEdgeSplitCost(const SmoothnessEdgeCost& edge,
                          const bool* linearize_exact)
      : edge(edge), linearize_exact(linearize_exact) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    double constant;
    residual[0] = RobustL1Rows(
        T(edge.edge_weight) * (a[0] - b[0]), edge.lambda_s, edge.scale,
        linearize_exact != nullptr && *linearize_exact, &constant);
    residual[1] = T(constant);
    return true;
  }

  SmoothnessEdgeCost edge;
  const bool* linearize_exact;
};

inline ceres::CostFunction* SmoothnessEdgeCost::Create(
    double edge_weight, double lambda_s, double scale, bool reweighted,
    const bool* linearize_exact) {
  const SmoothnessEdgeCost edge(edge_weight, lambda_s, scale);
  if (reweighted) {
    return new ceres::AutoDiffCostFunction<SmoothnessEdgeSplitCost, 2, 1, 1>(
        new SmoothnessEdgeSplitCost(edge, linearize_exact));
  }
  return new ceres::AutoDiffCostFunction<SmoothnessEdgeCost, 1, 1, 1>(
      new SmoothnessEdgeCost(edge));
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SMOOTHNESS_COST_H_
