// The motion field of a forward-looking sonar (the paper's Section III): the
// displacement of an image point s = (x_s, y_s) = (r cosθ, r sinθ) [m] under a
// small sonar motion, as a function of the unknown elevation φ.
//
// Sign convention. Eq. 9-14 and Fig. 4 of the paper are exact (to first
// order) for a static point whose sonar-frame coordinates change as
//     dp/dt = ω × p − t,
// i.e. `t` is the sonar's translation and `ω` the rotation of the scene as
// seen in the sonar frame. (Eq. 8 prints −ω × p; with that sign every ω term
// of Eq. 9 flips. We keep Eq. 9-14 and Fig. 4 as printed, since they are what
// readers compare against, and verify them against the projection of a moved
// point in the tests.) Over a frame interval this twist is the first-order
// log of source_from_target: ω = its rotation vector, t = −its translation;
// see TwistFromSourceFromTarget.
#ifndef FLS3D_SOLVER_MOTION_FIELD_H_
#define FLS3D_SOLVER_MOTION_FIELD_H_

#include <Eigen/Core>

#include "solver/rigid_motion.h"

namespace fls3d {

// A small 6-DoF motion over one time step in the convention above.
struct Twist {
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();  // (t_x, t_y, t_z)
  Eigen::Vector3d rotation_rad = Eigen::Vector3d::Zero();  // (ω_x, ω_y, ω_z)
};

// The source_from_target transform whose first-order motion is `twist` over
// a time step of `dt` (so dt -> 0 recovers Eq. 9 by finite differences).
Rigid3d SourceFromTargetOfTwist(const Twist& twist, double dt = 1.0);

// The twist (first-order log) of a source_from_target transform: ω = rotation
// vector, t = −translation. Exact inverse of SourceFromTargetOfTwist for
// dt = 1 in the rotation; the translation pairs with it to first order.
Twist TwistFromSourceFromTarget(const Rigid3d& source_from_target);

// Eq. 9: (dx_s/dt, dy_s/dt) [m per step], exact to first order in the motion.
Eigen::Vector2d MotionFieldExact(double range_m, double azimuth_rad,
                                 double elevation_rad, const Twist& twist);

// Eq. 10: Eq. 9 with cosφ ≈ 1 and the sinφ tanφ terms dropped.
Eigen::Vector2d MotionFieldApprox(double range_m, double azimuth_rad,
                                  double elevation_rad, const Twist& twist);

// ∂(ds/dt)/∂φ of Eq. 9 [m per step per rad]: how strongly the displacement
// of the pixel depends on its elevation. Zero for t_x, t_y, ω_z at φ = 0 —
// the paper's degeneracy.
Eigen::Vector2d MotionFieldElevationSensitivity(double range_m,
                                                double azimuth_rad,
                                                double elevation_rad,
                                                const Twist& twist);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_FIELD_H_
