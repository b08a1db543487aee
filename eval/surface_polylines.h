// The ground-truth surface of the paper's point-cloud metrics: "the entire
// sensible region" (Section V-A-3) of one frame, as polylines in the sonar
// frame [m]. The simulator writes, per beam, the section of the ensonified
// (first-hit, not shadowed) surface by that beam's centre-azimuth plane
// within the range window (datasets/sensed_surface.h): the same plane every
// point of an elevation map lies in (Eq. 3, point_cloud.h), so a perfect map
// lies on these curves. Each edge joins two vertices of one continuous
// surface; occlusion edges and surface changes break a polyline.
#ifndef FLS3D_EVAL_SURFACE_POLYLINES_H_
#define FLS3D_EVAL_SURFACE_POLYLINES_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "eval/point_cloud.h"

namespace fls3d {

struct SurfacePolylines {
  std::vector<Eigen::Vector3f> vertices;      // sonar frame [m]
  std::vector<std::array<int32_t, 2>> edges;  // vertex indices
};

// How many points SampleSurfacePolylines gives (a double: a hostile file
// may ask for more than an int holds). Requires spacing_m > 0.
double SurfaceSampleCount(const SurfacePolylines& surface, double spacing_m);

// A dense cloud on the polylines: every vertex, and along each edge points
// at most `spacing_m` apart (excluding its end vertices). Requires
// spacing_m > 0 and every edge index in range (CHECK).
PointCloud SampleSurfacePolylines(const SurfacePolylines& surface,
                                  double spacing_m);

}  // namespace fls3d

#endif  // FLS3D_EVAL_SURFACE_POLYLINES_H_
