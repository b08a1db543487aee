// The sonar renderer: images, ground-truth elevation and non-bijectivity
// diagnostics of a Scene seen by a forward-looking sonar.
//
// Sonar frame (FORMAT.md): x forward, y toward positive azimuth, z = x × y.
// The simulator mounts the sonar with y to STARBOARD, so z points DOWN
// towards the seabed and the seabed is seen at POSITIVE elevation; with the
// sonar at height h over a flat seabed and pitched down by the tilt τ, the
// boresight-plane ray of elevation φ has depression τ + φ and range r hits
// the seabed at
//   φ(r) = asin(h / r) - τ            (mount.h; the tilt - asin(h/r)
//                                      with φ counted positive upwards;
//                                      mount.h also gives the off-axis form).
//
// Model. For each beam, `azimuth_subsamples` sub-beams spread uniformly over
// the beam width, each with `elevation_rays` rays uniformly across the
// elevation aperture (uniform beam pattern, no side lobes). A ray that hits a
// surface at range r with incidence α (from the surface normal) returns, per
// unit solid angle dΩ = cosφ dφ dθ,
//   w = μ cos^(n-1)(α) · r^(tvg - 2) · 10^(-2 a r / 10),
// from Lambert's law σ0 = μ cos^n α (n = lambert_exponent = 2) over the
// patch r² dΩ / cos α that the ray tube cuts, two-way spherical spreading
// r^-4, a time-varying gain r^tvg (tvg_exponent; 2 = the usual "20 log r"
// that leaves the ensonified-area and incidence effects visible) and two-way
// absorption a [dB/m]. Neighbouring rays of one sub-beam that hit the same
// surface with a range step no larger than that of a surface seen at
// min_graze_deg are joined into a segment, and the segment's energy
// (mean w × its solid angle) is spread over the range bins it spans in
// proportion to overlap, so no bin between two rays is starved (no stripes).
// Rays without such a neighbour keep half their cell on their own bin. The
// pixel intensity is
//   I = gain · Σ energy / (Δr Δθ)        (independent of the grid size),
// a fixed global gain, never normalized per frame. Occluded ground gets no
// energy: shadows are exactly 0.
//
// Ground truth per pixel: the energy-weighted mean elevation of what it sees
// (the elevation of each contribution, linearly interpolated along its
// segment), NaN where no energy arrives; the energy-weighted standard
// deviation of those elevations (`elevation_spread`, large where a pixel sees
// several surfaces, i.e. is non-bijective); and the number of contributions
// (`hits`).
#ifndef FLS3D_DATASETS_SONAR_RENDERER_H_
#define FLS3D_DATASETS_SONAR_RENDERER_H_

#include <string>

#include "datasets/scene.h"
#include "solver/image.h"
#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"

namespace fls3d {

struct RendererOptions {
  int elevation_rays = 512;          // rays across the elevation aperture
  int azimuth_subsamples = 4;        // sub-beams per beam
  double gain = 3.0;                 // global intensity gain (unitless)
  double lambert_exponent = 2.0;     // n in σ0 = μ cos^n α (2 = Lambert)
  double tvg_exponent = 2.0;         // time-varying gain r^tvg (0 = none)
  double absorption_db_per_m = 0.3;  // one-way absorption [dB/m]
  double min_graze_deg = 2.0;  // steeper range steps break a segment [deg]
  // Vertical (elevation) beam pattern, two-way: a ray at elevation φ is
  // weighted by exp(-φ² / (2 σ²)), so a point's brightness depends on its
  // elevation within the aperture (ω_x and t_z change it). 0 = uniform.
  double vertical_beam_sigma_deg = 0.0;
  int num_threads = 0;  // 0 = all cores; output does not depend on it

  bool Check(std::string* error) const;
};

struct RenderedFrame {
  Image intensity;             // noise-free, in [0, 1] after clamping
  Image elevation_rad;         // energy-weighted mean elevation, NaN = none
  Image elevation_spread_rad;  // energy-weighted std of elevations, NaN = none
  Image hits;                  // number of ray/segment contributions
};

// Renders `scene` seen from `world_from_sonar`. `options` must Check().
void RenderSonarFrame(const Scene& scene, const SonarModel& sonar,
                      const Rigid3d& world_from_sonar,
                      const RendererOptions& options, RenderedFrame* frame);

}  // namespace fls3d

#endif  // FLS3D_DATASETS_SONAR_RENDERER_H_
