// Point clouds from elevation maps, for the paper's point-cloud metrics
// (Section V-A-3): each pixel with a finite elevation becomes the point of
// Eq. 3 at its range-bin centre, beam-centre azimuth and elevation, in the
// sonar frame [m].
#ifndef FLS3D_EVAL_POINT_CLOUD_H_
#define FLS3D_EVAL_POINT_CLOUD_H_

#include <Eigen/Core>
#include <vector>

#include "solver/image.h"
#include "solver/sonar_model.h"

namespace fls3d {

using PointCloud = std::vector<Eigen::Vector3d>;

// Requires elevation_rad to be sonar.rows() x sonar.cols() (CHECK).
PointCloud PointCloudFromElevation(const SonarModel& sonar,
                                   const Image& elevation_rad);

}  // namespace fls3d

#endif  // FLS3D_EVAL_POINT_CLOUD_H_
