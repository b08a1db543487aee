// The inverse warp of the paper's Algorithm 1: a target pixel (r_t, θ_t) with
// an elevation φ_t is lifted to 3D (Eq. 3), moved into the source frame by the
// known motion, projected back to source pixel coordinates (Eq. 4-5), and the
// source image is sampled there. Templated on the scalar type so that Ceres
// autodiff differentiates through it with respect to φ.
#ifndef FLS3D_SOLVER_INVERSE_WARP_H_
#define FLS3D_SOLVER_INVERSE_WARP_H_

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "solver/bilinear_sampler.h"
#include "solver/image.h"
#include "solver/mask.h"
#include "solver/rigid_motion.h"
#include "solver/sonar_model.h"

namespace fls3d {

// Where a target pixel lands in the source image.
template <typename T>
struct WarpedPixel {
  T row;            // continuous source row
  T col;            // continuous source column
  T elevation_rad;  // elevation of the point as seen from the source
  // True when the point projects into the source fan: in front of the sonar,
  // inside the range window and azimuth fan, and within the elevation
  // aperture (the source sonar ensonifies it).
  bool inside;
};

// An elevation given by its cosine and sine: callers that warp many pixels
// at the same few elevations (the sweep's hypotheses) tabulate them once.
struct ElevationCosSin {
  explicit ElevationCosSin(double elevation_rad)
      : cos(std::cos(elevation_rad)), sin(std::sin(elevation_rad)) {}
  double cos;
  double sin;
};

class InverseWarp {
 public:
  // `sonar` must outlive the warp. The same sensor takes both images.
  InverseWarp(const SonarModel& sonar, const Rigid3d& source_from_target)
      : sonar_(&sonar),
        rotation_(source_from_target.rotation.normalized().toRotationMatrix()),
        translation_(source_from_target.translation) {}

  const SonarModel& sonar() const { return *sonar_; }
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation() const { return translation_; }

  // Algorithm 1, lines 2-4, for the target pixel (row_t, col_t).
  template <typename T>
  WarpedPixel<T> Warp(double row_t, double col_t,
                      const T& elevation_rad) const {
    return Project<T>(SourcePoint(row_t, col_t, elevation_rad));
  }

  // Lines 3-4 from a point in the source frame (also used by the motion
  // refinement's warp, motion_warp.h, which perturbs the motion).
  template <typename T>
  WarpedPixel<T> Project(const Eigen::Matrix<T, 3, 1>& point_in_source) const {
    WarpedPixel<T> out;
    out.inside = SourceCoordinates(point_in_source, &out.row, &out.col);
    out.elevation_rad = ElevationOfPoint(point_in_source);
    return out;
  }

  // Whether the target pixel at this elevation lies inside the source fan
  // (Warp().inside without the source elevation's atan2).
  bool Sees(double row_t, double col_t, double elevation_rad) const {
    double row_s, col_s;
    return SourceCoordinates(SourcePoint(row_t, col_t, elevation_rad), &row_s,
                             &col_s);
  }

  // Algorithm 1, line 5: the warped pixel and its bilinearly sampled source
  // intensity. Returns whether the pixel is inside the source fan; the
  // intensity is set either way (border-clamped) so that callers may decide.
  // Without `warped` the source elevation is not computed (the solver's
  // every evaluation warps every pixel: one atan2 fewer).
  template <typename T>
  bool WarpAndSample(const Image& source, double row_t, double col_t,
                     const T& elevation_rad, T* intensity,
                     WarpedPixel<T>* warped = nullptr) const {
    if (warped != nullptr) {
      *warped = Warp(row_t, col_t, elevation_rad);
      *intensity = SampleBilinear(source, warped->row, warped->col);
      return warped->inside;
    }
    T row_s, col_s;
    const bool inside = SourceCoordinates(
        SourcePoint(row_t, col_t, elevation_rad), &row_s, &col_s);
    *intensity = SampleBilinear(source, row_s, col_s);
    return inside;
  }

  // WarpAndSample (without `warped`) at a tabulated elevation: the same
  // result (to the libm's sincos against its cos and sin: none with glibc)
  // without the elevation's sine and cosine, which were a fifth of the
  // sweep's warps (57 hypotheses per pixel).
  bool WarpAndSample(const Image& source, double row_t, double col_t,
                     const ElevationCosSin& elevation,
                     double* intensity) const {
    double row_s, col_s;
    const bool inside = SourceCoordinates(
        SourcePoint(row_t, col_t, elevation.cos, elevation.sin), &row_s,
        &col_s);
    *intensity = SampleBilinear(source, row_s, col_s);
    return inside;
  }

 private:
  // Lines 2-3: the target pixel's point at this elevation (Eq. 3), in the
  // source frame. Beam centres (integer columns, every caller's hot path)
  // take cos θ and sin θ from the sonar's tables; the rotation multiplies
  // in double so that a Jet's derivative is carried at no extra cost.
  template <typename T>
  Eigen::Matrix<T, 3, 1> SourcePoint(double row_t, double col_t,
                                     const T& elevation_rad) const {
    using std::cos;
    using std::sin;
    return SourcePoint(row_t, col_t, cos(elevation_rad), sin(elevation_rad));
  }
  template <typename T>
  Eigen::Matrix<T, 3, 1> SourcePoint(double row_t, double col_t,
                                     const T& cos_elevation,
                                     const T& sin_elevation) const {
    const double range_t = sonar_->RangeOfRow(row_t);
    double cos_azimuth, sin_azimuth;
    const int col = static_cast<int>(col_t);
    if (col == col_t && col >= 0 && col < sonar_->cols()) {
      cos_azimuth = sonar_->beam_cos(col);
      sin_azimuth = sonar_->beam_sin(col);
    } else {
      const double azimuth_t = sonar_->AzimuthOfCol(col_t);
      cos_azimuth = std::cos(azimuth_t);
      sin_azimuth = std::sin(azimuth_t);
    }
    const Eigen::Matrix<T, 3, 1> p = PointFromPolar(
        range_t, cos_azimuth, sin_azimuth, cos_elevation, sin_elevation);
    Eigen::Matrix<T, 3, 1> q;
    for (int i = 0; i < 3; ++i) {
      q[i] = rotation_(i, 0) * p[0] + rotation_(i, 1) * p[1] +
             rotation_(i, 2) * p[2] + translation_[i];
    }
    return q;
  }

  // Line 4 without the source elevation: continuous source pixel and
  // whether the point is inside the source fan (Project's row, col, inside).
  template <typename T>
  bool SourceCoordinates(const Eigen::Matrix<T, 3, 1>& q, T* row_s,
                         T* col_s) const {
    using std::atan2;
    using std::sqrt;
    const T range_s = sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
    *row_s = sonar_->RowOfRange(range_s);
    *col_s = sonar_->ColOfAzimuth(atan2(q.y(), q.x()));
    const double x = ScalarValue(q.x()), y = ScalarValue(q.y()),
                 z = ScalarValue(q.z());
    return x > 0.0 && sonar_->InImage(*row_s, *col_s) &&
           sonar_->PointInAperture(x, y, z);
  }

  const SonarModel* sonar_;
  Eigen::Matrix3d rotation_;
  Eigen::Vector3d translation_;
};

// Algorithm 1 over a whole image: the synthetic target view Ĩ_t from the
// source image and the target elevation map [rad]. Pixels whose elevation is
// not finite, or whose warp leaves the source fan, get 0 in `synthetic` and 0
// in `valid` (1 elsewhere). `valid` may be null.
void WarpImage(const InverseWarp& warp, const Image& source,
               const Image& elevation_rad, Image* synthetic, Mask* valid);

}  // namespace fls3d

#endif  // FLS3D_SOLVER_INVERSE_WARP_H_
