// A source's motion as a Ceres parameter block on SE(3), for refining the
// navigation's source_from_target jointly with the elevation map
// (elevation_solver.h, refine_motion).
//
// Block layout (7 doubles): [qx, qy, qz, qw, tx, ty, tz], Eigen's quaternion
// order, on ceres::ProductManifold<EigenQuaternionManifold,
// EuclideanManifold<3>>. Ceres's quaternion Plus is q' = [cos|δ|, sin|δ| δ/|δ|]
// ⊗ q, a left rotation by the rotation vector ω = 2δ, and t' = t + δt.
//
// The solver's own motion coordinates ξ = (ω [rad], δt [m]) are those of the
// navigation prior and of the reported σ: R = Exp(ω) R_nav, t = t_nav + δt,
// in the source frame (ω about the source's x, y, z axes).
#ifndef FLS3D_SOLVER_MOTION_BLOCK_H_
#define FLS3D_SOLVER_MOTION_BLOCK_H_

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "solver/rigid_motion.h"

namespace fls3d {

using MotionBlock = std::array<double, 7>;
using MotionVector = Eigen::Matrix<double, 6, 1>;  // ξ: [ω rad, δt m]
using SE3Manifold = ceres::ProductManifold<ceres::EigenQuaternionManifold,
                                           ceres::EuclideanManifold<3>>;

MotionBlock BlockFromRigid(const Rigid3d& source_from_target);
Rigid3d RigidFromBlock(const double* block);

// ξ of `motion` relative to `reference`: ω = Log(R Rrefᵀ), δt = t - t_ref.
MotionVector MotionDifference(const Rigid3d& motion, const Rigid3d& reference);

// J_ambient (rows x 7, row-major) from J_ξ (rows x 6, row-major) at the
// block: Ceres multiplies the former by the manifold's PlusJacobian P (7x6)
// and must get dr/dδ = J_ξ dξ/dδ, with dξ/dδ = diag(2, 2, 2, 1, 1, 1). The
// quaternion part uses P_q's pseudo-inverse, (P_qᵀ P_q)⁻¹ P_qᵀ (P_q's
// columns are orthogonal; the radial direction, which P_q ignores, gets 0).
// AmbientFromMotion gives M (6x7, row-major) with J_ambient = J_ξ M.
void AmbientFromMotion(const double* block, double* m_6x7);

// A refined motion's uncertainty (motion_posterior.h).
struct SourceMotionPosterior {
  MotionVector prior_sigma;      // ω [rad], t [m]
  MotionVector posterior_sigma;  // marginal, elevation unknown
  MotionVector sigma_given_elevation;
  MotionVector correlation_with_elevation;  // in [0, 1]
  // posterior_sigma < kMotionFixedRatio × prior_sigma, per component.
  bool fixed_by_images[6] = {};
};

// What the motions' remaining uncertainty does to the elevation map: at the
// joint optimum an error δξ of the motions moves the elevations by
//   δφ = -A δξ,   A = H_φφ⁻¹ H_φξ,
// so with δξ ~ N(0, S⁻¹) the elevation error it implies has the covariance
// A S⁻¹ Aᵀ. Its diagonal per unknown, and the share of each motion
// component k (ω_x .. t_z over all sources: A's columns of k with S⁻¹'s
// block of k, the cross terms between components left out).
// mean_abs_error = √(2/π) mean σ is the expected MAE of that error alone;
// the whole MAE is not below it (for an error independent of it with zero
// mean, E|e + δφ| >= E|δφ| by Jensen).
struct ElevationErrorFromMotion {
  std::vector<double> sigma_rad;  // per unknown
  double mean_abs_error_rad = 0.0;
  double mean_abs_error_of_component_rad[6] = {};  // ω_x, ω_y, ω_z, t_x ..
};

// "wx", "wy", "wz", "tx", "ty", "tz": a MotionVector's components in its
// order; "none" for any other index.
const char* MotionComponentName(int component);

// The component (0..5) with the largest share of the implied error; -1 when
// every share is 0.
int DominantComponent(const ElevationErrorFromMotion& error);

// A component counts as fixed by the images when its posterior σ is below
// this share of its prior σ.
constexpr double kMotionFixedRatio = 0.5;

// The navigation prior: r = W ξ(x, nav), W = diag(1/σ), 6 residuals. σ are
// [rad] for ω and [m] for δt, all > 0.
struct MotionPriorCost {
  MotionPriorCost(const Rigid3d& navigation, const MotionVector& sigma);

  template <typename T>
  bool operator()(const T* const block, T* residual) const {
    // q Rnavᵀ as a quaternion, then its rotation vector (Ceres's w-first).
    const Eigen::Quaternion<T> q(block[3], block[0], block[1], block[2]);
    const Eigen::Quaternion<T> d =
        q.normalized() * navigation_rotation_inverse_.cast<T>();
    const T wxyz[4] = {d.w(), d.x(), d.y(), d.z()};
    T omega[3];
    ceres::QuaternionToAngleAxis(wxyz, omega);
    for (int k = 0; k < 3; ++k) {
      residual[k] = omega[k] * T(inverse_sigma_[k]);
      residual[3 + k] = (block[4 + k] - T(navigation_translation_[k])) *
                        T(inverse_sigma_[3 + k]);
    }
    return true;
  }

  static ceres::CostFunction* Create(const Rigid3d& navigation,
                                     const MotionVector& sigma) {
    return new ceres::AutoDiffCostFunction<MotionPriorCost, 6, 7>(
        new MotionPriorCost(navigation, sigma));
  }

  Eigen::Quaterniond navigation_rotation_inverse_;
  Eigen::Vector3d navigation_translation_;
  MotionVector inverse_sigma_;
};

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_BLOCK_H_
