// The inverse warp differentiated in the elevation and in the motion at
// once, for the motion refinement (motion_block.h): one ceres::Jet with
// seven derivatives, [φ, ω_x, ω_y, ω_z, δt_x, δt_y, δt_z], at ξ = 0 of the
// left perturbation p_s = Exp(ω) R p_t + t + δt (first order in ξ, exact
// derivatives at the current motion).
#ifndef FLS3D_SOLVER_MOTION_WARP_H_
#define FLS3D_SOLVER_MOTION_WARP_H_

#include <ceres/jet.h>

#include "solver/inverse_warp.h"

namespace fls3d {

using MotionJet = ceres::Jet<double, 7>;

// The sampled source intensity of target pixel (row_t, col_t) at elevation
// `elevation_rad`, with its seven derivatives; returns WarpAndSample's
// inside flag.
inline bool MotionWarpAndSample(const InverseWarp& warp, const Image& source,
                                double row_t, double col_t,
                                double elevation_rad, MotionJet* intensity) {
  const SonarModel& sonar = warp.sonar();
  const MotionJet phi(elevation_rad, 0);
  const MotionJet range(sonar.RangeOfRow(row_t));
  const MotionJet azimuth(sonar.AzimuthOfCol(col_t));
  using Vector3J = Eigen::Matrix<MotionJet, 3, 1>;
  const Vector3J rotated =
      warp.rotation().cast<MotionJet>() * PointFromPolar(range, azimuth, phi);
  Vector3J omega, delta_t;
  for (int k = 0; k < 3; ++k) {
    omega[k] = MotionJet(0.0, 1 + k);
    delta_t[k] = MotionJet(0.0, 4 + k);
  }
  const Vector3J point_in_source = rotated + omega.cross(rotated) +
                                   warp.translation().cast<MotionJet>() +
                                   delta_t;
  const WarpedPixel<MotionJet> w = warp.Project(point_in_source);
  *intensity = SampleBilinear(source, w.row, w.col);
  return w.inside;
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_WARP_H_
