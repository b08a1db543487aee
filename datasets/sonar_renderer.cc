#include "datasets/sonar_renderer.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "util/check_error.h"
#include "util/thread_pool.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

struct RaySample {
  bool hit = false;
  int surface_id = -1;
  double range_m = 0.0;
  double elevation_rad = 0.0;
  double weight = 0.0;  // w per unit solid angle (header)
};

// Per-column accumulators over range bins.
struct ColumnBins {
  explicit ColumnBins(int rows)
      : energy(rows, 0.0), phi(rows, 0.0), phi2(rows, 0.0), count(rows, 0.0) {}
  std::vector<double> energy, phi, phi2, count;
  void Add(int bin, double e, double elevation) {
    energy[bin] += e;
    phi[bin] += e * elevation;
    phi2[bin] += e * elevation * elevation;
    count[bin] += 1.0;
  }
};

class ColumnDepositor {
 public:
  ColumnDepositor(const SonarModel& sonar, ColumnBins* bins)
      : range_min_(sonar.geometry().range_min_m),
        step_(sonar.range_resolution_m()),
        rows_(sonar.rows()),
        bins_(bins) {}

  void Point(double range_m, double elevation, double energy) {
    const double b = std::floor((range_m - range_min_) / step_);
    if (b < 0.0 || b >= rows_) return;
    bins_->Add(static_cast<int>(b), energy, elevation);
  }

  // Spreads `energy` uniformly in range over [r_a, r_b], the elevation
  // varying linearly from phi_a to phi_b.
  void Segment(double r_a, double phi_a, double r_b, double phi_b,
               double energy) {
    if (r_b < r_a) {
      std::swap(r_a, r_b);
      std::swap(phi_a, phi_b);
    }
    const double length = r_b - r_a;
    if (length < 1e-12) {
      Point(r_a, 0.5 * (phi_a + phi_b), energy);
      return;
    }
    const int first =
        std::max(0, static_cast<int>(std::floor((r_a - range_min_) / step_)));
    const int last = std::min(
        rows_ - 1, static_cast<int>(std::floor((r_b - range_min_) / step_)));
    for (int i = first; i <= last; ++i) {
      const double edge0 = range_min_ + i * step_;
      const double lo = std::max(r_a, edge0);
      const double hi = std::min(r_b, edge0 + step_);
      if (hi <= lo) continue;
      const double mid = 0.5 * (lo + hi);
      const double phi = phi_a + (phi_b - phi_a) * (mid - r_a) / length;
      bins_->Add(i, energy * (hi - lo) / length, phi);
    }
  }

 private:
  double range_min_;
  double step_;
  int rows_;
  ColumnBins* bins_;
};

}  // namespace

bool RendererOptions::Check(std::string* error) const {
  if (elevation_rays < 2 || elevation_rays > 100000) {
    return Fail(error, "elevation_rays = " + Num(elevation_rays) +
                           " must be in [2, 100000]");
  }
  if (azimuth_subsamples < 1 || azimuth_subsamples > 64) {
    return Fail(error, "azimuth_subsamples = " + Num(azimuth_subsamples) +
                           " must be in [1, 64]");
  }
  if (!(gain > 0.0) || !std::isfinite(gain)) {
    return Fail(error, "gain = " + Num(gain) + " must be > 0");
  }
  if (!(lambert_exponent >= 1.0 && lambert_exponent <= 10.0)) {
    return Fail(error, "lambert_exponent = " + Num(lambert_exponent) +
                           " must be in [1, 10]");
  }
  if (!(tvg_exponent >= 0.0 && tvg_exponent <= 4.0)) {
    return Fail(error,
                "tvg_exponent = " + Num(tvg_exponent) + " must be in [0, 4]");
  }
  if (!(absorption_db_per_m >= 0.0 && absorption_db_per_m <= 10.0)) {
    return Fail(error, "absorption_db_per_m = " + Num(absorption_db_per_m) +
                           " must be in [0, 10]");
  }
  if (!(min_graze_deg > 0.0 && min_graze_deg < 45.0)) {
    return Fail(
        error, "min_graze_deg = " + Num(min_graze_deg) + " must be in (0, 45)");
  }
  if (!(vertical_beam_sigma_deg >= 0.0 && vertical_beam_sigma_deg <= 90.0)) {
    return Fail(error,
                "vertical_beam_sigma_deg = " + Num(vertical_beam_sigma_deg) +
                    " must be in [0, 90]");
  }
  if (num_threads < 0) {
    return Fail(error, "num_threads = " + Num(num_threads) + " must be >= 0");
  }
  return true;
}

namespace {

// What every ray of a frame shares: the sonar's pose, the elevation fan and
// the echo model's constants (sonar_renderer.h).
struct RayFan {
  RayFan(const SonarModel& sonar, const Rigid3d& world_from_sonar,
         const RendererOptions& options)
      : rotation(world_from_sonar.rotation.normalized().toRotationMatrix()),
        origin(world_from_sonar.translation),
        n(options.elevation_rays),
        half_aperture(sonar.max_elevation_rad()),
        d_phi(2.0 * half_aperture / n),
        max_trace_m(sonar.geometry().range_max_m +
                    2.0 * sonar.range_resolution_m()),
        join_factor(d_phi / std::tan(DegToRad(options.min_graze_deg))),
        absorption(-0.2 * options.absorption_db_per_m * std::log(10.0)),
        n_minus_1(options.lambert_exponent - 1.0),
        range_power(options.tvg_exponent - 2.0),
        beam_sigma_rad(DegToRad(options.vertical_beam_sigma_deg)) {}

  double BeamPattern(double elevation_rad) const {
    if (!(beam_sigma_rad > 0.0)) return 1.0;
    const double u = elevation_rad / beam_sigma_rad;
    return std::exp(-0.5 * u * u);
  }

  // Traces the fan's n rays at `azimuth`: hit, range, surface and echo
  // weight of each.
  void Trace(const Scene& scene, double azimuth,
             std::vector<RaySample>* rays) const {
    for (int k = 0; k < n; ++k) {
      RaySample& ray = (*rays)[k];
      ray.elevation_rad = -half_aperture + (k + 0.5) * d_phi;
      const Eigen::Vector3d dir =
          rotation * PointFromPolar(1.0, azimuth, ray.elevation_rad);
      RayHit hit;
      ray.hit = scene.Intersect(origin, dir, max_trace_m, &hit);
      if (!ray.hit) continue;
      ray.surface_id = hit.surface_id;
      ray.range_m = hit.range_m;
      const double cos_incidence = std::max(0.0, -hit.normal.dot(dir));
      ray.weight = hit.reflectivity * std::pow(cos_incidence, n_minus_1) *
                   std::pow(hit.range_m, range_power) *
                   std::exp(absorption * hit.range_m) *
                   BeamPattern(ray.elevation_rad);
    }
  }

  // Whether rays a and b hit one surface close enough to be one segment.
  bool Joined(const RaySample& a, const RaySample& b) const {
    return b.hit && b.surface_id == a.surface_id &&
           std::abs(a.range_m - b.range_m) <=
               0.5 * (a.range_m + b.range_m) * join_factor;
  }

  // Deposits one azimuth's traced rays: joined neighbours share their cells
  // as a segment; the rest keep half a cell at their own range.
  void Deposit(const std::vector<RaySample>& rays, double d_theta,
               ColumnDepositor* depositor) const {
    for (int k = 0; k < n; ++k) {
      const RaySample& a = rays[k];
      if (!a.hit) continue;
      const double cell = d_theta * std::cos(a.elevation_rad) * d_phi;
      const bool joined_below = k > 0 && Joined(a, rays[k - 1]);
      const bool joined_above = k + 1 < n && Joined(a, rays[k + 1]);
      if (joined_above) {
        const RaySample& b = rays[k + 1];
        const double mean_phi = 0.5 * (a.elevation_rad + b.elevation_rad);
        const double energy =
            0.5 * (a.weight + b.weight) * d_theta * std::cos(mean_phi) * d_phi;
        depositor->Segment(a.range_m, a.elevation_rad, b.range_m,
                           b.elevation_rad, energy);
      } else {
        depositor->Point(a.range_m, a.elevation_rad, 0.5 * a.weight * cell);
      }
      if (!joined_below) {
        depositor->Point(a.range_m, a.elevation_rad, 0.5 * a.weight * cell);
      }
    }
  }

  Eigen::Matrix3d rotation;
  Eigen::Vector3d origin;
  int n;
  double half_aperture, d_phi, max_trace_m, join_factor, absorption;
  double n_minus_1, range_power, beam_sigma_rad;
};

// Column j of the frame from its bins: hit counts, intensity (energy times
// `scale`, clipped at 1) and the energy-weighted elevation mean and spread.
void WriteColumn(const ColumnBins& bins, int j, double gain, double scale,
                 RenderedFrame* frame) {
  for (int i = 0; i < frame->intensity.rows(); ++i) {
    frame->hits(i, j) = static_cast<float>(bins.count[i]);
    const double e = bins.energy[i];
    if (!(e > 0.0)) continue;
    frame->intensity(i, j) =
        static_cast<float>(std::min(1.0, gain > 0 ? scale * e : 0.0));
    const double mean = bins.phi[i] / e;
    const double var = std::max(0.0, bins.phi2[i] / e - mean * mean);
    frame->elevation_rad(i, j) = static_cast<float>(mean);
    frame->elevation_spread_rad(i, j) = static_cast<float>(std::sqrt(var));
  }
}

}  // namespace

void RenderSonarFrame(const Scene& scene, const SonarModel& sonar,
                      const Rigid3d& world_from_sonar,
                      const RendererOptions& options, RenderedFrame* frame) {
  std::string error;
  CHECK(options.Check(&error)) << error;
  const int rows = sonar.rows(), cols = sonar.cols();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  frame->intensity = Image(rows, cols, 0.0f);
  frame->elevation_rad = Image(rows, cols, static_cast<float>(nan));
  frame->elevation_spread_rad = Image(rows, cols, static_cast<float>(nan));
  frame->hits = Image(rows, cols, 0.0f);
  const RayFan fan(sonar, world_from_sonar, options);
  const double d_r = sonar.range_resolution_m();

  ParallelFor(cols, options.num_threads, [&](int j) {
    ColumnBins bins(rows);
    ColumnDepositor depositor(sonar, &bins);
    std::vector<RaySample> rays(fan.n);
    const double az_lo = sonar.AzimuthOfCol(j - 0.5);
    const double az_hi = sonar.AzimuthOfCol(j + 0.5);
    const int subsamples = options.azimuth_subsamples;
    const double d_theta = (az_hi - az_lo) / subsamples;
    for (int s = 0; s < subsamples; ++s) {
      fan.Trace(scene, az_lo + (s + 0.5) * d_theta, &rays);
      fan.Deposit(rays, d_theta, &depositor);
    }
    const double scale = options.gain / (d_r * (az_hi - az_lo));
    WriteColumn(bins, j, options.gain, scale, frame);
  });
}

}  // namespace fls3d
