#include "solver/rigid_motion.h"

#include <gtest/gtest.h>

namespace fls3d {
namespace {

TEST(RigidMotionTest, InverseComposesToIdentity) {
  const Rigid3d a = RigidFromRotationVector(Eigen::Vector3d(0.1, -0.2, 0.3),
                                            Eigen::Vector3d(1.0, 2.0, -3.0));
  const Rigid3d id = a * a.Inverse();
  EXPECT_NEAR(id.translation.norm(), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(id.rotation.w()), 1.0, 1e-14);
}

TEST(RigidMotionTest, SourceFromTargetMapsTargetPointsIntoSource) {
  const Rigid3d world_from_target = RigidFromRotationVector(
      Eigen::Vector3d(0.0, 0.3, 0.1), Eigen::Vector3d(5.0, 1.0, -2.0));
  const Rigid3d world_from_source = RigidFromRotationVector(
      Eigen::Vector3d(0.2, 0.25, 0.0), Eigen::Vector3d(5.1, 0.9, -2.0));
  const Eigen::Vector3d point_in_target(3.0, 0.2, -0.1);
  const Eigen::Vector3d point_in_world = world_from_target * point_in_target;
  const Eigen::Vector3d expected = world_from_source.Inverse() * point_in_world;
  const Eigen::Vector3d got =
      SourceFromTarget(world_from_source, world_from_target) * point_in_target;
  EXPECT_NEAR((got - expected).norm(), 0.0, 1e-12);
}

TEST(RigidMotionTest, RotationVectorRoundTrip) {
  const Eigen::Vector3d w(0.05, -0.1, 0.02);
  const Rigid3d t = RigidFromRotationVector(w, Eigen::Vector3d::Zero());
  EXPECT_NEAR((RotationVector(t) - w).norm(), 0.0, 1e-14);
  EXPECT_NEAR(RotationVector(Rigid3d()).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace fls3d
