// How the simulated sonar sits over the seabed: at height h above the local
// seabed, pitched down by the tilt τ about its y axis (y to starboard, z
// down; sonar_renderer.h). Over a flat seabed the boresight-plane ray
// (azimuth 0) at elevation φ has depression τ + φ and meets the seabed at
// range r with
//   φ(r) = asin(h / r) - τ.
// At azimuth θ the ray's depression is asin(sinτ cosθ cosφ + cosτ sinφ), so
//   φ(r, θ) = asin(h / (r ρ)) - atan2(sinτ cosθ, cosτ),
//   ρ = sqrt(sin²τ cos²θ + cos²τ).
// FitMount chooses h and τ so that range_min..range_max map onto the
// elevation band ±fill·aperture/2 (the seabed band fills the image).
#ifndef FLS3D_DATASETS_MOUNT_H_
#define FLS3D_DATASETS_MOUNT_H_

#include <string>

#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"

namespace fls3d {

struct Mount {
  double height_m = 1.026;  // sonar above the local seabed [m]
  double tilt_deg = 23.9;   // downward pitch of the boresight [deg]

  bool Check(std::string* error) const;
};

// The mount whose flat-seabed band spans elevations [+f·a/2 at range_min,
// -f·a/2 at range_max], a = aperture, f = fill in (0, 1].
Mount FitMount(const SonarGeometry& sonar, double fill = 1.0);

// Closed-form flat-seabed elevation [rad] at range r and azimuth θ (NaN when
// the seabed is not reached).
double FlatSeabedElevation(const Mount& mount, double range_m,
                           double azimuth_rad = 0.0);

// world_from_sonar for a sonar at world (x, y) with heading yaw [rad] about
// world z (down), at height `mount.height_m` above the seabed height
// `ground_height_m` (positive up), pitched down by the tilt.
Rigid3d MountedPose(const Mount& mount, double x_m, double y_m, double yaw_rad,
                    double ground_height_m);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_MOUNT_H_
