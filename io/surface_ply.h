// surface/NAME.ply: a frame's dense ground-truth surface
// (eval/surface_polylines.h; docs/format_extensions.md). Binary
// little-endian PLY, exactly:
//   ply
//   format binary_little_endian 1.0
//   comment ...                       (any number)
//   element vertex N                  property float x, y, z  [m, sonar frame]
//   element edge M                    property int vertex1, vertex2
//   end_header
// then N x 12 and M x 8 bytes. MeshLab and Open3D read it as a line set.
#ifndef FLS3D_IO_SURFACE_PLY_H_
#define FLS3D_IO_SURFACE_PLY_H_

#include <string>

#include "eval/surface_polylines.h"

namespace fls3d {

std::string SurfacePlyBytes(const SurfacePolylines& surface);
// Writes atomically.
bool WriteSurfacePly(const std::string& path, const SurfacePolylines& surface,
                     std::string* error);
// Any other layout, a size that disagrees with the counts, a non-finite
// vertex, one farther than max_radius_m from the sonar, or an edge index out
// of range is an error naming the file and field.
bool ReadSurfacePly(const std::string& path, double max_radius_m,
                    SurfacePolylines* surface, std::string* error);

}  // namespace fls3d

#endif  // FLS3D_IO_SURFACE_PLY_H_
