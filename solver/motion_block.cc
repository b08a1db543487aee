#include "solver/motion_block.h"

#include <Eigen/Dense>

namespace fls3d {

MotionBlock BlockFromRigid(const Rigid3d& source_from_target) {
  const Eigen::Quaterniond q = source_from_target.rotation.normalized();
  const Eigen::Vector3d& t = source_from_target.translation;
  return {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
}

Rigid3d RigidFromBlock(const double* block) {
  const Eigen::Quaterniond q(block[3], block[0], block[1], block[2]);
  return Rigid3d(q.normalized(), Eigen::Vector3d(block[4], block[5], block[6]));
}

MotionVector MotionDifference(const Rigid3d& motion, const Rigid3d& reference) {
  const Eigen::AngleAxisd d(
      (motion.rotation * reference.rotation.conjugate()).normalized());
  MotionVector xi;
  xi.head<3>() = d.angle() * d.axis();
  // The shortest rotation: AngleAxis returns angles in [0, π].
  xi.tail<3>() = motion.translation - reference.translation;
  return xi;
}

void AmbientFromMotion(const double* block, double* m_6x7) {
  Eigen::Map<Eigen::Matrix<double, 6, 7, Eigen::RowMajor>> m(m_6x7);
  m.setZero();
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> p;
  ceres::EigenQuaternionManifold().PlusJacobian(block, p.data());
  // dξ_ω/dδ = 2: J_q P_q = 2 J_ω with J_q = J_ω · 2 (P_qᵀ P_q)⁻¹ P_qᵀ.
  m.topLeftCorner<3, 4>() = 2.0 * (p.transpose() * p).inverse() * p.transpose();
  m.bottomRightCorner<3, 3>().setIdentity();
}

MotionPriorCost::MotionPriorCost(const Rigid3d& navigation,
                                 const MotionVector& sigma)
    : navigation_rotation_inverse_(
          navigation.rotation.normalized().conjugate()),
      navigation_translation_(navigation.translation),
      inverse_sigma_(sigma.cwiseInverse()) {}

const char* MotionComponentName(int component) {
  static const char* const kNames[6] = {"wx", "wy", "wz", "tx", "ty", "tz"};
  if (component < 0 || component >= 6) return "none";
  return kNames[component];
}

int DominantComponent(const ElevationErrorFromMotion& error) {
  int dominant = -1;
  double largest = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (error.mean_abs_error_of_component_rad[k] > largest) {
      largest = error.mean_abs_error_of_component_rad[k];
      dominant = k;
    }
  }
  return dominant;
}

}  // namespace fls3d
