#include "eval/surface_polylines.h"

#include <glog/logging.h>

#include <cmath>

namespace fls3d {

namespace {

// Intervals of length <= spacing_m on the edge p-q (at least one).
double Intervals(const Eigen::Vector3f& p, const Eigen::Vector3f& q,
                 double spacing_m) {
  return std::max(1.0, std::ceil((q - p).cast<double>().norm() / spacing_m));
}

}  // namespace

double SurfaceSampleCount(const SurfacePolylines& surface, double spacing_m) {
  CHECK_GT(spacing_m, 0.0);
  const int num_vertices = static_cast<int>(surface.vertices.size());
  double count = static_cast<double>(num_vertices);
  for (const auto& [a, b] : surface.edges) {
    CHECK(a >= 0 && a < num_vertices && b >= 0 && b < num_vertices);
    count += Intervals(surface.vertices[a], surface.vertices[b], spacing_m) - 1;
  }
  return count;
}

PointCloud SampleSurfacePolylines(const SurfacePolylines& surface,
                                  double spacing_m) {
  PointCloud cloud;
  cloud.reserve(static_cast<size_t>(SurfaceSampleCount(surface, spacing_m)));
  for (const Eigen::Vector3f& v : surface.vertices) {
    cloud.push_back(v.cast<double>());
  }
  for (const auto& [a, b] : surface.edges) {
    const Eigen::Vector3d p = surface.vertices[a].cast<double>();
    const Eigen::Vector3d q = surface.vertices[b].cast<double>();
    // n intervals of length <= spacing: n - 1 interior points.
    const int n = static_cast<int>(
        Intervals(surface.vertices[a], surface.vertices[b], spacing_m));
    for (int k = 1; k < n; ++k) cloud.push_back(p + (q - p) * (double(k) / n));
  }
  return cloud;
}

}  // namespace fls3d
