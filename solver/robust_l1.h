// The robust L1 norm of the solver's photometric and smoothness terms, folded
// into the residual so that a residual block needs no ceres::LossFunction.
//
// The cost of a residual r with weight w and scale a is
//   ½ ρ(r²),  ρ(s) = 2 a w (√(1 + s/a²) − 1),
// Ceres's ScaledLoss(SoftLOneLoss(a), w / a): w r² / (2a) below the scale,
// w |r| above it (the L1 of Eq. 15-16). RobustL1Residual returns f with
// ½ f² = ½ ρ(r²):
//   f = r √(2w / (a (q + 1))),  q = √(1 + r²/a²),
// which is smooth at r = 0 (no sign or division by |r|), so Jets give its
// exact derivative. Gauss-Newton on f is iteratively reweighted least squares
// on the L1 cost; it minimizes the same cost as the LossFunction form and
// lets one residual block hold several robust residuals of a pixel (Ceres
// applies one loss per block, and each block costs ~0.1 µs of overhead).
#ifndef FLS3D_SOLVER_ROBUST_L1_H_
#define FLS3D_SOLVER_ROBUST_L1_H_

#include <ceres/jet.h>

#include <cmath>

namespace fls3d {

// `weight` w >= 0, `scale` a > 0 (same units as r).
template <typename T>
T RobustL1Residual(const T& r, double weight, double scale) {
  using std::sqrt;
  const T q = sqrt(T(1.0) + r * r / (scale * scale));
  return r * sqrt(T(2.0 * weight / scale) / (q + T(1.0)));
}

// ½ ρ(r²): the cost RobustL1Residual represents.
inline double RobustL1Cost(double r, double weight, double scale) {
  return weight * scale * (std::sqrt(1.0 + r * r / (scale * scale)) - 1.0);
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ROBUST_L1_H_
