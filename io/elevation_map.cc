#include "io/elevation_map.h"

#include <cmath>
#include <sstream>

#include "io/npy_file.h"

namespace fls3d {

bool CheckElevationMap(const Image& map, double max_elevation_rad,
                       const std::string& path, std::string* error) {
  const double bound = max_elevation_rad + kElevationBoundSlackRad;
  for (int i = 0; i < map.rows(); ++i) {
    for (int j = 0; j < map.cols(); ++j) {
      const float v = map(i, j);
      if (std::isnan(v) || std::abs(v) <= bound) continue;
      std::ostringstream s;
      s << path << ": value " << v << " at (" << i << ", " << j << ") is "
        << (std::isinf(v) ? "infinite" : "outside the aperture")
        << ": elevations are NaN (no value) or within +-" << max_elevation_rad
        << " rad";
      *error = s.str();
      return false;
    }
  }
  return true;
}

bool ReadElevationMap(const std::string& path, const SonarGeometry& sonar,
                      Image* map, std::string* error) {
  return ReadNpyFloat32(path, sonar.num_range_bins, sonar.num_beams, map,
                        error) &&
         CheckElevationMap(*map, DegToRad(sonar.elevation_aperture_deg) / 2.0,
                           path, error);
}

int CountFinitePixels(const Image& map) {
  int count = 0;
  for (size_t p = 0; p < map.size(); ++p) count += std::isfinite(map.data()[p]);
  return count;
}

}  // namespace fls3d
