// Rigid transforms between sonar frames, named by the frames they map
// (COLMAP's convention): `b_from_a * point_in_a = point_in_b`.
#ifndef FLS3D_SOLVER_RIGID_MOTION_H_
#define FLS3D_SOLVER_RIGID_MOTION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace fls3d {

struct Rigid3d {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // unit
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();         // [m]

  Rigid3d() = default;
  Rigid3d(const Eigen::Quaterniond& q, const Eigen::Vector3d& t)
      : rotation(q), translation(t) {}

  Rigid3d Inverse() const {
    const Eigen::Quaterniond q_inv = rotation.conjugate();
    return Rigid3d(q_inv, -(q_inv * translation));
  }

  // Applies the transform; templated so that points carrying ceres::Jet
  // derivatives pass through unchanged in type.
  template <typename T>
  Eigen::Matrix<T, 3, 1> operator*(const Eigen::Matrix<T, 3, 1>& point) const {
    return rotation.toRotationMatrix().cast<T>() * point +
           translation.cast<T>();
  }

  Rigid3d operator*(const Rigid3d& other) const {
    return Rigid3d(rotation * other.rotation,
                   rotation * other.translation + translation);
  }
};

// FORMAT.md: source_from_target = inverse(world_from_sonar[s]) *
// world_from_sonar[t].
inline Rigid3d SourceFromTarget(const Rigid3d& world_from_source,
                                const Rigid3d& world_from_target) {
  return world_from_source.Inverse() * world_from_target;
}

// A rigid transform from a rotation vector [rad] (axis times angle) and a
// translation [m].
Rigid3d RigidFromRotationVector(const Eigen::Vector3d& rotation_vector_rad,
                                const Eigen::Vector3d& translation_m);

// The rotation vector [rad] of a rigid transform's rotation.
Eigen::Vector3d RotationVector(const Rigid3d& transform);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_RIGID_MOTION_H_
