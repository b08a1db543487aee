#include "datasets/mount.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

}  // namespace

bool Mount::Check(std::string* error) const {
  if (!(height_m > 0.0 && height_m <= 100.0)) {
    return Fail(error, "height_m = " + Num(height_m) + " must be in (0, 100]");
  }
  if (!(tilt_deg >= -90.0 && tilt_deg <= 90.0)) {
    return Fail(error, "tilt_deg = " + Num(tilt_deg) + " must be in [-90, 90]");
  }
  return true;
}

Mount FitMount(const SonarGeometry& sonar, double fill) {
  const double band = fill * DegToRad(sonar.elevation_aperture_deg);
  const double r0 = sonar.range_min_m, r1 = sonar.range_max_m;
  // asin(h / r0) - asin(h / r1) grows monotonically with h on (0, r0]:
  // bisect for the h that makes it equal to the band.
  double lo = 0.0, hi = r0;
  for (int i = 0; i < 200; ++i) {
    const double h = 0.5 * (lo + hi);
    if (std::asin(h / r0) - std::asin(h / r1) < band) {
      lo = h;
    } else {
      hi = h;
    }
  }
  Mount mount;
  mount.height_m = 0.5 * (lo + hi);
  mount.tilt_deg = RadToDeg(std::asin(mount.height_m / r0) - 0.5 * band);
  return mount;
}

double FlatSeabedElevation(const Mount& mount, double range_m,
                           double azimuth_rad) {
  const double tilt = DegToRad(mount.tilt_deg);
  const double a = std::sin(tilt) * std::cos(azimuth_rad);
  const double b = std::cos(tilt);
  const double s = mount.height_m / (range_m * std::hypot(a, b));
  if (!(s <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  return std::asin(s) - std::atan2(a, b);
}

Rigid3d MountedPose(const Mount& mount, double x_m, double y_m, double yaw_rad,
                    double ground_height_m) {
  // Pitch down = rotation by -tilt about y: x -> (cos τ, 0, sin τ), which
  // points down in the z-down world.
  const Eigen::Quaterniond q =
      Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ())) *
      Eigen::Quaterniond(Eigen::AngleAxisd(-DegToRad(mount.tilt_deg),
                                           Eigen::Vector3d::UnitY()));
  return Rigid3d(
      q.normalized(),
      Eigen::Vector3d(x_m, y_m, -(ground_height_m + mount.height_m)));
}

}  // namespace fls3d
