// The geometry of a 2D forward-looking sonar (FORMAT.md, sonar.json) and its
// projection model (the paper's Eq. 3-5).
//
// Frames: x forward (boresight), y toward positive azimuth, z = x × y. A point
// at range r, azimuth θ and elevation φ is (r cosφ cosθ, r cosφ sinθ, r sinφ)
// (Eq. 3); the image keeps (r, θ) and loses φ (Eq. 4-5).
//
// Pixels: row i is the range bin centred at r_i = range_min + (i + 0.5) Δr;
// column j is the beam centred at θ_j (uniform over the fov, or from a beam
// table). Continuous coordinates use the same convention: integer values are
// pixel centres, and the imaged fan spans [-0.5, H - 0.5] × [-0.5, W - 0.5].
#ifndef FLS3D_SOLVER_SONAR_MODEL_H_
#define FLS3D_SOLVER_SONAR_MODEL_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "solver/scalar.h"

namespace fls3d {

constexpr double kPi = 3.14159265358979323846;
inline double DegToRad(double deg) { return deg * kPi / 180.0; }
inline double RadToDeg(double rad) { return rad * 180.0 / kPi; }

// The fields of sonar.json (FORMAT.md). Defaults describe an ARIS Explorer
// 3000-like sensor: 128 beams over 30°, 14° elevation aperture, 512 bins of
// about 3 mm starting at 2 m.
// Upper bounds on the image size, checked before anything is allocated
// (issue 21): 16384 range bins, 4096 beams, 2^22 pixels (16 MB per float
// image). ARIS recordings reach about 4000 x 128; Table I is 512 x 128.
constexpr int kMaxRangeBins = 16384;
constexpr int kMaxBeams = 4096;
constexpr int64_t kMaxSonarPixels = int64_t{1} << 22;

struct SonarGeometry {
  double range_min_m = 2.0;       // near edge of the imaged range [m]
  double range_max_m = 3.536;     // far edge of the imaged range [m]
  int num_range_bins = 512;       // image rows H
  int num_beams = 128;            // image columns W
  double azimuth_fov_deg = 30.0;  // total azimuth aperture [deg]
  // Optional beam-centre azimuths [deg], W strictly increasing values within
  // ±azimuth_fov_deg/2; when non-empty they override uniform spacing (ARIS
  // beam tables).
  std::vector<double> beam_angles_deg;
  double elevation_aperture_deg = 14.0;  // total elevation aperture [deg]

  // False, with a message naming the field, its value and the bound, when a
  // field is out of range.
  bool Check(std::string* error) const;
};

class SonarModel {
 public:
  // Requires geometry.Check() to hold (CHECK-fails otherwise: validate user
  // input with SonarGeometry::Check first).
  explicit SonarModel(const SonarGeometry& geometry);

  const SonarGeometry& geometry() const { return geometry_; }
  int rows() const { return geometry_.num_range_bins; }
  int cols() const { return geometry_.num_beams; }
  // Range resolution Δr [m] (the paper's ρ).
  double range_resolution_m() const { return range_step_m_; }
  // Elevation bound aperture/2 [rad]; φ lies in [-bound, +bound].
  double max_elevation_rad() const { return max_elevation_rad_; }
  // Mean beam spacing Δθ [rad]; γ = r Δθ is the tangential resolution.
  double mean_beam_spacing_rad() const;
  // Azimuth of the fan edges [rad]: half a beam beyond the outer beam centres.
  double min_azimuth_rad() const { return AzimuthOfCol(-0.5); }
  double max_azimuth_rad() const { return AzimuthOfCol(cols() - 0.5); }
  // Beam-centre azimuths [rad], one per column.
  const std::vector<double>& beam_azimuths_rad() const { return beam_rad_; }
  // cos θ_j and sin θ_j of beam centre j, 0 <= j < cols(): the warp of every
  // pixel at every evaluation needs them, and they never change.
  double beam_cos(int col) const { return beam_cos_[col]; }
  double beam_sin(int col) const { return beam_sin_[col]; }

  // Continuous row <-> range [m].
  template <typename T>
  T RangeOfRow(const T& row) const {
    static_assert(!std::is_integral<T>::value,
                  "pass a floating-point coordinate (an int would truncate)");
    return T(geometry_.range_min_m) + (row + T(0.5)) * T(range_step_m_);
  }
  template <typename T>
  T RowOfRange(const T& range_m) const {
    static_assert(!std::is_integral<T>::value,
                  "pass a floating-point coordinate (an int would truncate)");
    return (range_m - T(geometry_.range_min_m)) / T(range_step_m_) - T(0.5);
  }

  // Continuous column <-> azimuth [rad]. Between beam centres the mapping is
  // linear (monotone); beyond the outer centres it continues with the outer
  // spacing, so the fan edge lies half a beam outside.
  template <typename T>
  T AzimuthOfCol(const T& col) const {
    static_assert(!std::is_integral<T>::value,
                  "pass a floating-point coordinate (an int would truncate)");
    const int last = cols() - 1;
    const double c = ScalarValue(col);
    int j = static_cast<int>(std::floor(c));
    j = std::min(std::max(j, 0), last - 1);
    const double a0 = beam_rad_[j];
    const double a1 = beam_rad_[j + 1];
    return T(a0) + (col - T(j)) * T(a1 - a0);
  }
  template <typename T>
  T ColOfAzimuth(const T& azimuth_rad) const {
    static_assert(!std::is_integral<T>::value,
                  "pass a floating-point coordinate (an int would truncate)");
    const double a = ScalarValue(azimuth_rad);
    // Index of the first beam centre above a, clamped to an inner segment.
    const auto it = std::upper_bound(beam_rad_.begin(), beam_rad_.end(), a);
    int j = static_cast<int>(it - beam_rad_.begin()) - 1;
    j = std::min(std::max(j, 0), cols() - 2);
    const double a0 = beam_rad_[j];
    const double a1 = beam_rad_[j + 1];
    return T(j) + (azimuth_rad - T(a0)) / T(a1 - a0);
  }

  // True when continuous pixel coordinates lie inside the imaged fan.
  template <typename T>
  bool InImage(const T& row, const T& col) const {
    const double r = ScalarValue(row), c = ScalarValue(col);
    return r >= -0.5 && r <= rows() - 0.5 && c >= -0.5 && c <= cols() - 0.5;
  }
  // True when the elevation lies inside the aperture.
  template <typename T>
  bool InAperture(const T& elevation_rad) const {
    return std::abs(ScalarValue(elevation_rad)) <= max_elevation_rad_;
  }
  // The same for the point (x, y, z) in the sonar frame, without its
  // elevation: |z| <= tan(bound) |(x, y)|, i.e. |atan2(z, |(x, y)|)| <= bound.
  bool PointInAperture(double x, double y, double z) const {
    return z * z <= tan_max_elevation_ * tan_max_elevation_ * (x * x + y * y);
  }

 private:
  SonarGeometry geometry_;
  double range_step_m_;
  double max_elevation_rad_;
  double tan_max_elevation_;
  std::vector<double> beam_rad_;
  std::vector<double> beam_cos_, beam_sin_;
};

// Eq. 3 with the azimuth and the elevation given by their cosines and sines
// (a beam centre's, SonarModel::beam_cos/beam_sin; a tabulated elevation's).
template <typename T, typename S>
Eigen::Matrix<T, 3, 1> PointFromPolar(const S& range_m, const S& cos_azimuth,
                                      const S& sin_azimuth,
                                      const T& cos_elevation,
                                      const T& sin_elevation) {
  const T horizontal = range_m * cos_elevation;
  return Eigen::Matrix<T, 3, 1>(horizontal * cos_azimuth,
                                horizontal * sin_azimuth,
                                range_m * sin_elevation);
}

// Eq. 3 with the azimuth given by its cosine and sine: the warp's hot path.
template <typename T, typename S>
Eigen::Matrix<T, 3, 1> PointFromPolar(const S& range_m, const S& cos_azimuth,
                                      const S& sin_azimuth,
                                      const T& elevation_rad) {
  using std::cos;
  using std::sin;
  return PointFromPolar<T, S>(range_m, cos_azimuth, sin_azimuth,
                              cos(elevation_rad), sin(elevation_rad));
}

// Eq. 3: spherical (r, θ, φ) -> Cartesian point in the sonar frame.
template <typename T>
Eigen::Matrix<T, 3, 1> PointFromPolar(const T& range_m, const T& azimuth_rad,
                                      const T& elevation_rad) {
  using std::cos;
  using std::sin;
  return PointFromPolar<T, T>(range_m, cos(azimuth_rad), sin(azimuth_rad),
                              elevation_rad);
}

// The elevation of a point in the sonar frame: atan2(z, |(x, y)|).
template <typename T>
T ElevationOfPoint(const Eigen::Matrix<T, 3, 1>& point) {
  using std::atan2;
  using std::sqrt;
  return atan2(point.z(), sqrt(point.x() * point.x() + point.y() * point.y()));
}

// Inverse of Eq. 3. The azimuth is atan2(y, x) and the elevation
// atan2(z, |(x, y)|), both well defined in the forward half-space.
template <typename T>
void PolarFromPoint(const Eigen::Matrix<T, 3, 1>& point, T* range_m,
                    T* azimuth_rad, T* elevation_rad) {
  using std::atan2;
  using std::sqrt;
  const T rho2 = point.x() * point.x() + point.y() * point.y();
  *range_m = sqrt(rho2 + point.z() * point.z());
  *azimuth_rad = atan2(point.y(), point.x());
  *elevation_rad = ElevationOfPoint(point);
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SONAR_MODEL_H_
