#include "eval/point_cloud.h"

#include <glog/logging.h>

#include <cmath>

namespace fls3d {

PointCloud PointCloudFromElevation(const SonarModel& sonar,
                                   const Image& elevation_rad) {
  CHECK_EQ(elevation_rad.rows(), sonar.rows());
  CHECK_EQ(elevation_rad.cols(), sonar.cols());
  PointCloud cloud;
  for (int i = 0; i < sonar.rows(); ++i) {
    const double range_m = sonar.RangeOfRow(double(i));
    for (int j = 0; j < sonar.cols(); ++j) {
      const double phi = elevation_rad(i, j);
      if (!std::isfinite(phi)) continue;
      cloud.push_back(
          PointFromPolar(range_m, sonar.AzimuthOfCol(double(j)), phi));
    }
  }
  return cloud;
}

}  // namespace fls3d
