#include "datasets/sensed_surface.h"

#include <glog/logging.h>

#include <cmath>

#include "util/check_error.h"
#include "util/thread_pool.h"

namespace fls3d {
namespace {

struct BeamHit {
  bool hit = false;  // a first hit inside the range window
  int surface_id = -1;
  double range_m = 0.0;
  int vertex = -1;
};

}  // namespace

bool SensedSurfaceOptions::Check(std::string* error) const {
  if (elevation_rays < 2 || elevation_rays > 100000) {
    return check::Fail(error, "elevation_rays = " + check::Num(elevation_rays) +
                                  " must be in [2, 100000]");
  }
  if (!(min_graze_deg > 0.0 && min_graze_deg < 45.0)) {
    return check::Fail(error, "min_graze_deg = " + check::Num(min_graze_deg) +
                                  " must be in (0, 45)");
  }
  if (num_threads < 0) {
    return check::Fail(
        error, "num_threads = " + check::Num(num_threads) + " must be >= 0");
  }
  return true;
}

namespace {

// One beam's polylines, vertex indices local to the beam.
SurfacePolylines TraceBeam(const Scene& scene, const SonarModel& sonar,
                           const Rigid3d& world_from_sonar, int col,
                           const SensedSurfaceOptions& options) {
  const Eigen::Matrix3d rotation =
      world_from_sonar.rotation.normalized().toRotationMatrix();
  const int n = options.elevation_rays;
  const double half_aperture = sonar.max_elevation_rad();
  const double d_phi = 2.0 * half_aperture / (n - 1);
  const double join_factor = d_phi / std::tan(DegToRad(options.min_graze_deg));
  const double range_min = sonar.geometry().range_min_m;
  const double range_max = sonar.geometry().range_max_m;
  const double azimuth = sonar.AzimuthOfCol(double(col));
  SurfacePolylines beam;
  BeamHit previous;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d dir_sonar =
        PointFromPolar(1.0, azimuth, -half_aperture + k * d_phi);
    RayHit ray;
    BeamHit h;
    if (scene.Intersect(world_from_sonar.translation, rotation * dir_sonar,
                        range_max, &ray) &&
        ray.range_m >= range_min) {
      h = {true, ray.surface_id, ray.range_m,
           static_cast<int>(beam.vertices.size())};
      beam.vertices.push_back((ray.range_m * dir_sonar).cast<float>());
      if (previous.hit && previous.surface_id == h.surface_id &&
          std::abs(h.range_m - previous.range_m) <=
              0.5 * (h.range_m + previous.range_m) * join_factor) {
        beam.edges.push_back({previous.vertex, h.vertex});
      }
    }
    previous = h;
  }
  return beam;
}

}  // namespace

SurfacePolylines TraceSensedSurface(const Scene& scene, const SonarModel& sonar,
                                    const Rigid3d& world_from_sonar,
                                    const SensedSurfaceOptions& options) {
  std::string error;
  CHECK(options.Check(&error)) << error;
  std::vector<SurfacePolylines> beams(sonar.cols());
  ParallelFor(sonar.cols(), options.num_threads, [&](int j) {
    beams[j] = TraceBeam(scene, sonar, world_from_sonar, j, options);
  });
  // Concatenated in beam order, so the output never depends on threads.
  SurfacePolylines surface;
  for (const SurfacePolylines& beam : beams) {
    const int32_t offset = static_cast<int32_t>(surface.vertices.size());
    surface.vertices.insert(surface.vertices.end(), beam.vertices.begin(),
                            beam.vertices.end());
    for (const auto& [a, b] : beam.edges) {
      surface.edges.push_back({a + offset, b + offset});
    }
  }
  return surface;
}

}  // namespace fls3d
