#include "solver/inverse_warp.h"

#include <glog/logging.h>

#include <cmath>

namespace fls3d {

void WarpImage(const InverseWarp& warp, const Image& source,
               const Image& elevation_rad, Image* synthetic, Mask* valid) {
  const SonarModel& sonar = warp.sonar();
  CHECK_EQ(source.rows(), sonar.rows());
  CHECK_EQ(source.cols(), sonar.cols());
  CHECK_EQ(elevation_rad.rows(), sonar.rows());
  CHECK_EQ(elevation_rad.cols(), sonar.cols());
  *synthetic = Image(sonar.rows(), sonar.cols(), 0.0f);
  if (valid != nullptr) *valid = Mask(sonar.rows(), sonar.cols());
  for (int i = 0; i < sonar.rows(); ++i) {
    for (int j = 0; j < sonar.cols(); ++j) {
      const double phi = elevation_rad(i, j);
      if (!std::isfinite(phi)) continue;
      double intensity = 0.0;
      if (!warp.WarpAndSample(source, i, j, phi, &intensity)) continue;
      (*synthetic)(i, j) = static_cast<float>(intensity);
      if (valid != nullptr) (*valid)(i, j) = 1;
    }
  }
}

}  // namespace fls3d
