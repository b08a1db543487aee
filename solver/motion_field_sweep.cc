#include "solver/motion_field_sweep.h"

#include <cmath>
#include <sstream>

#include "solver/sonar_model.h"

namespace fls3d {
namespace {

bool Finite(const char* name, double v, std::string* error) {
  if (std::isfinite(v)) return true;
  *error = std::string("--") + name + " must be a finite number";
  return false;
}

bool Within(const char* name, double v, double bound, std::string* error) {
  if (!Finite(name, v, error)) return false;
  if (std::abs(v) <= bound) return true;
  std::ostringstream s;
  s << "--" << name << " = " << v << " must be in [-" << bound << ", " << bound
    << "]";
  *error = s.str();
  return false;
}

}  // namespace

bool MotionFlags::Check(std::string* error) const {
  return Within("tx", tx, 1000.0, error) && Within("ty", ty, 1000.0, error) &&
         Within("tz", tz, 1000.0, error) &&
         Within("wx", wx_deg, 180.0, error) &&
         Within("wy", wy_deg, 180.0, error) &&
         Within("wz", wz_deg, 180.0, error);
}

Twist MotionFlags::ToTwist() const {
  Twist twist;
  twist.translation_m = Eigen::Vector3d(tx, ty, tz);
  twist.rotation_rad =
      Eigen::Vector3d(DegToRad(wx_deg), DegToRad(wy_deg), DegToRad(wz_deg));
  return twist;
}

bool MotionFieldSweepOptions::Check(std::string* error) const {
  if (!Finite("range_m", range_m, error) ||
      !Finite("elevation_deg", elevation_deg, error) ||
      !Finite("azimuth_min_deg", azimuth_min_deg, error) ||
      !Finite("azimuth_max_deg", azimuth_max_deg, error) ||
      !Finite("azimuth_step_deg", azimuth_step_deg, error)) {
    return false;
  }
  std::ostringstream s;
  if (range_m <= 0.0 || range_m > 1000.0) {
    s << "--range_m = " << range_m << " must be in (0, 1000]";
  } else if (std::abs(elevation_deg) >= 90.0) {
    s << "--elevation_deg = " << elevation_deg << " must be in (-90, 90)";
  } else if (azimuth_max_deg < azimuth_min_deg ||
             std::abs(azimuth_min_deg) >= 90.0 ||
             std::abs(azimuth_max_deg) >= 90.0) {
    s << "--azimuth_min_deg/--azimuth_max_deg = " << azimuth_min_deg << "/"
      << azimuth_max_deg << " must satisfy -90 < min <= max < 90";
  } else if (azimuth_step_deg <= 0.0 ||
             (azimuth_max_deg - azimuth_min_deg) / azimuth_step_deg > 1e6) {
    s << "--azimuth_step_deg = " << azimuth_step_deg
      << " must be > 0 and give at most 1e6 samples";
  }
  *error = s.str();
  return error->empty();
}

int MotionFieldSweepOptions::NumSamples() const {
  return static_cast<int>(std::floor(
             (azimuth_max_deg - azimuth_min_deg) / azimuth_step_deg + 1e-9)) +
         1;
}

std::vector<MotionFieldSample> MotionFieldSweep(
    const MotionFieldSweepOptions& options, const Twist& twist) {
  const double phi = DegToRad(options.elevation_deg);
  std::vector<MotionFieldSample> samples(options.NumSamples());
  for (size_t k = 0; k < samples.size(); ++k) {
    MotionFieldSample& sample = samples[k];
    sample.azimuth_deg = options.azimuth_min_deg +
                         static_cast<double>(k) * options.azimuth_step_deg;
    const double theta = DegToRad(sample.azimuth_deg);
    sample.exact_m = MotionFieldExact(options.range_m, theta, phi, twist);
    sample.approx_m = MotionFieldApprox(options.range_m, theta, phi, twist);
  }
  return samples;
}

}  // namespace fls3d
