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
// exact derivative. It minimizes the same cost as the LossFunction form and
// lets one residual block hold several robust residuals of a pixel (Ceres
// applies one loss per block, and each block costs ~0.1 µs of overhead).
//
// Gauss-Newton on that f is not reweighted least squares: above the scale
// f ≈ sign(r) √(2w|r|), whose linearization has half the curvature of the
// L1's majorizer w r² / (2|r|), so a step on a linear r lands at -r, not 0
// (Ceres's SoftLOneLoss does the same). Solves converged at a rate of about
// 0.5 per iteration, with Ceres's step quality ρ ≈ 0.47 (docs/speed.md).
// RobustL1Split is the reweighted form: one residual
//   f₁ = r √(w / (a q)), its weight √ρ'(r²) held at r's value,
// whose step moves a linear r to 0, and one constant residual
//   f₀ = (q − 1) √(a w / q)  (no derivative),
// with ½ (f₁² + f₀²) = ½ ρ(r²) and f₁ ∂f₁ = ρ'(r²) r ∂r, the cost's exact
// gradient: the same cost and stationary points, a majorizing model. It is
// a model for the steps only: the derivative Ceres sees is not f₁'s, so it
// is no Jacobian for a Laplace approximation (the diagnosis keeps the exact
// form). RobustL1Rows gives either form in the reweighted layout, so that a
// problem built for the steps can still be linearized exactly (the exact f
// and a zero constant: the same cost, f² = f₁² + f₀²).
#ifndef FLS3D_SOLVER_ROBUST_L1_H_
#define FLS3D_SOLVER_ROBUST_L1_H_

#include <ceres/jet.h>

#include <cmath>

#include "solver/scalar.h"

namespace fls3d {

// `weight` w >= 0, `scale` a > 0 (same units as r).
template <typename T>
T RobustL1Residual(const T& r, double weight, double scale) {
  using std::sqrt;
  const T q = sqrt(T(1.0) + r * r / (scale * scale));
  return r * sqrt(T(2.0 * weight / scale) / (q + T(1.0)));
}

// The moving residual f₁ of the reweighted form (above); `constant` gets f₀.
template <typename T>
T RobustL1Split(const T& r, double weight, double scale, double* constant) {
  using std::sqrt;
  const double value = ScalarValue(r);
  const double q = sqrt(1.0 + value * value / (scale * scale));
  *constant = (q - 1.0) * sqrt(scale * weight / q);
  return r * sqrt(weight / (scale * q));
}

// The rows of a reweighted-layout residual: f₁ and f₀, or with `exact` the
// exact f (RobustL1Residual) and f₀ = 0.
template <typename T>
T RobustL1Rows(const T& r, double weight, double scale, bool exact,
               double* constant) {
  if (exact) {
    *constant = 0.0;
    return RobustL1Residual(r, weight, scale);
  }
  return RobustL1Split(r, weight, scale, constant);
}

// ½ ρ(r²): the cost RobustL1Residual represents.
inline double RobustL1Cost(double r, double weight, double scale) {
  return weight * scale * (std::sqrt(1.0 + r * r / (scale * scale)) - 1.0);
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_ROBUST_L1_H_
