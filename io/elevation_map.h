// The one rule for every elevation map fls3d reads (issue 21, cases 11-12;
// docs/format_extensions.md, "Elevation values"): ground truth
// (SEQ/elevation/NAME.npy), predictions (`eval --predictions`) and earlier
// solutions (`diagnose/filter --solution`), for solve, diagnose, filter,
// label and eval alike:
//   NaN                                no value at this pixel (no truth, no
//                                      estimate); a map may be all NaN
//   finite with |φ| <= aperture/2      a value [rad]
//   ±inf, or finite beyond aperture/2  an error naming the file, the pixel
//                                      and the value
// (aperture/2 plus kElevationBoundSlackRad, for values rounded to float).
#ifndef FLS3D_IO_ELEVATION_MAP_H_
#define FLS3D_IO_ELEVATION_MAP_H_

#include <string>

#include "solver/image.h"
#include "solver/sonar_model.h"

namespace fls3d {

constexpr double kElevationBoundSlackRad = 1e-5;

// Checks `map` (read from `path`) against the rule for a sonar whose
// elevation bound is `max_elevation_rad` (= aperture/2).
bool CheckElevationMap(const Image& map, double max_elevation_rad,
                       const std::string& path, std::string* error);

// Reads a '<f4' map of the sonar's size (io/npy_file.h) and checks it.
bool ReadElevationMap(const std::string& path, const SonarGeometry& sonar,
                      Image* map, std::string* error);

// Pixels with a value (finite).
int CountFinitePixels(const Image& map);

}  // namespace fls3d

#endif  // FLS3D_IO_ELEVATION_MAP_H_
