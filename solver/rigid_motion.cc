#include "solver/rigid_motion.h"

namespace fls3d {

Rigid3d RigidFromRotationVector(const Eigen::Vector3d& rotation_vector_rad,
                                const Eigen::Vector3d& translation_m) {
  const double angle = rotation_vector_rad.norm();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (angle > 0.0) {
    q = Eigen::Quaterniond(
        Eigen::AngleAxisd(angle, rotation_vector_rad / angle));
  }
  return Rigid3d(q, translation_m);
}

Eigen::Vector3d RotationVector(const Rigid3d& transform) {
  const Eigen::AngleAxisd aa(transform.rotation.normalized());
  return aa.angle() * aa.axis();
}

}  // namespace fls3d
