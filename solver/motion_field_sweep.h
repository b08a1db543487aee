// The motion field of one pixel over an azimuth sweep (Fig. 4 of the paper):
// Eq. 9 (exact) and Eq. 10 (approximate) for one range, elevation and
// per-frame motion. `fls3d motion-field` and Python's fls3d.motion_field
// share it, so both check their inputs with the same words (the CLI's flag
// names: --range_m, --wx, ...).
#ifndef FLS3D_SOLVER_MOTION_FIELD_SWEEP_H_
#define FLS3D_SOLVER_MOTION_FIELD_SWEEP_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "solver/motion_field.h"

namespace fls3d {

// A per-frame motion in the CLI's units: translations [m], rotations [deg].
struct MotionFlags {
  double tx = 0.0, ty = 0.0, tz = 0.0;              // [m]
  double wx_deg = 0.0, wy_deg = 0.0, wz_deg = 0.0;  // [deg]

  // Finite, at most 1 km and half a turn (--wx 1e308 overflowed the field
  // to -inf); the message names the flag.
  bool Check(std::string* error) const;
  Twist ToTwist() const;
};

struct MotionFieldSweepOptions {
  double range_m = 3.5;        // range r of the pixel
  double elevation_deg = 3.5;  // elevation φ of the pixel
  double azimuth_min_deg = -15.0;
  double azimuth_max_deg = 15.0;
  double azimuth_step_deg = 0.5;

  // At most 1e6 samples, so the sweep's size is bounded before allocating.
  bool Check(std::string* error) const;
  int NumSamples() const;  // valid after Check()
};

struct MotionFieldSample {
  double azimuth_deg = 0.0;
  Eigen::Vector2d exact_m = Eigen::Vector2d::Zero();   // Eq. 9 (dx, dy)
  Eigen::Vector2d approx_m = Eigen::Vector2d::Zero();  // Eq. 10 (dx, dy)
};

// The sweep from azimuth_min_deg in steps of azimuth_step_deg up to
// azimuth_max_deg; `options` must pass Check().
std::vector<MotionFieldSample> MotionFieldSweep(
    const MotionFieldSweepOptions& options, const Twist& twist);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_MOTION_FIELD_SWEEP_H_
