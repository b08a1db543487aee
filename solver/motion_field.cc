#include "solver/motion_field.h"

#include <ceres/jet.h>

#include <cmath>

namespace fls3d {

Rigid3d SourceFromTargetOfTwist(const Twist& twist, double dt) {
  // p_s = exp(ω dt) p_t − t dt  gives dp/dt = ω × p − t at dt -> 0.
  return RigidFromRotationVector(twist.rotation_rad * dt,
                                 -twist.translation_m * dt);
}

Twist TwistFromSourceFromTarget(const Rigid3d& source_from_target) {
  Twist twist;
  twist.rotation_rad = RotationVector(source_from_target);
  twist.translation_m = -source_from_target.translation;
  return twist;
}

namespace {

// Eq. 9 with the option of Eq. 10's approximations, in the paper's terms;
// templated on φ's type so that a Jet gives ∂/∂φ exactly.
template <typename T>
Eigen::Matrix<T, 2, 1> MotionField(double r, double theta, const T& phi,
                                   const Twist& twist, bool approximate) {
  using std::cos;
  using std::sin;
  using std::tan;
  const double tx = twist.translation_m.x();
  const double ty = twist.translation_m.y();
  const double tz = twist.translation_m.z();
  const double wx = twist.rotation_rad.x();
  const double wy = twist.rotation_rad.y();
  const double wz = twist.rotation_rad.z();
  const double xs = r * std::cos(theta);
  const double ys = r * std::sin(theta);
  const T sin_phi = sin(phi);
  const T tan_phi = tan(phi);
  const T inv_cos = approximate ? T(1.0) : T(1.0) / cos(phi);
  const T st = approximate ? T(0.0) : sin_phi * tan_phi;  // second order
  const double r2 = r * r;
  Eigen::Matrix<T, 2, 1> d;
  d.x() = -tx * inv_cos - (tz * sin_phi / r) * xs - wz * ys +
          (st * tx / r2) * xs * xs +
          (st * ty / r2 + tan_phi * wx / r) * xs * ys +
          (tan_phi * wy / r) * ys * ys;
  d.y() = -ty * inv_cos - (tz * sin_phi / r) * ys + wz * xs +
          (st * ty / r2) * ys * ys +
          (st * tx / r2 - tan_phi * wy / r) * xs * ys -
          (tan_phi * wx / r) * xs * xs;
  return d;
}

}  // namespace

Eigen::Vector2d MotionFieldExact(double range_m, double azimuth_rad,
                                 double elevation_rad, const Twist& twist) {
  return MotionField(range_m, azimuth_rad, elevation_rad, twist, false);
}

Eigen::Vector2d MotionFieldApprox(double range_m, double azimuth_rad,
                                  double elevation_rad, const Twist& twist) {
  return MotionField(range_m, azimuth_rad, elevation_rad, twist, true);
}

Eigen::Vector2d MotionFieldElevationSensitivity(double range_m,
                                                double azimuth_rad,
                                                double elevation_rad,
                                                const Twist& twist) {
  using Jet = ceres::Jet<double, 1>;
  const Eigen::Matrix<Jet, 2, 1> d =
      MotionField(range_m, azimuth_rad, Jet(elevation_rad, 0), twist,
                  /*approximate=*/false);
  return Eigen::Vector2d(d.x().v[0], d.y().v[0]);
}

}  // namespace fls3d
