#include "solver/sonar_model.h"

#include <glog/logging.h>

#include <sstream>

#include "util/check_error.h"

namespace fls3d {
namespace {

using check::Fail;
using check::Num;

}  // namespace

bool SonarGeometry::Check(std::string* error) const {
  if (!std::isfinite(range_min_m) || range_min_m <= 0.0) {
    return Fail(error, "range_min_m = " + Num(range_min_m) + " must be > 0");
  }
  if (!std::isfinite(range_max_m) || range_max_m <= range_min_m) {
    return Fail(error, "range_max_m = " + Num(range_max_m) +
                           " must be > range_min_m = " + Num(range_min_m));
  }
  if (num_range_bins < 2 || num_range_bins > kMaxRangeBins) {
    return Fail(error, "num_range_bins = " + std::to_string(num_range_bins) +
                           " must be in [2, " + std::to_string(kMaxRangeBins) +
                           "]");
  }
  if (num_beams < 2 || num_beams > kMaxBeams) {
    return Fail(error, "num_beams = " + std::to_string(num_beams) +
                           " must be in [2, " + std::to_string(kMaxBeams) +
                           "]");
  }
  if (int64_t{num_range_bins} * num_beams > kMaxSonarPixels) {
    return Fail(error, "num_range_bins = " + std::to_string(num_range_bins) +
                           " times num_beams = " + std::to_string(num_beams) +
                           " must be <= " + std::to_string(kMaxSonarPixels) +
                           " pixels");
  }
  if (!std::isfinite(azimuth_fov_deg) || azimuth_fov_deg <= 0.0 ||
      azimuth_fov_deg >= 180.0) {
    return Fail(error, "azimuth_fov_deg = " + Num(azimuth_fov_deg) +
                           " must be in (0, 180)");
  }
  if (!std::isfinite(elevation_aperture_deg) || elevation_aperture_deg <= 0.0 ||
      elevation_aperture_deg >= 90.0) {
    return Fail(error, "elevation_aperture_deg = " +
                           Num(elevation_aperture_deg) + " must be in (0, 90)");
  }
  if (!beam_angles_deg.empty()) {
    if (static_cast<int>(beam_angles_deg.size()) != num_beams) {
      return Fail(error,
                  "beam_angles_deg has " + Num(beam_angles_deg.size()) +
                      " values, num_beams = " + std::to_string(num_beams));
    }
    for (size_t j = 0; j < beam_angles_deg.size(); ++j) {
      const double a = beam_angles_deg[j];
      // A beam centre outside the field of view is a table for another
      // sonar (or a typo); the tolerance absorbs rounding of the edges.
      const double half_fov = azimuth_fov_deg / 2.0;
      if (!std::isfinite(a) || std::abs(a) > half_fov + 1e-6) {
        return Fail(error, "beam_angles_deg[" + Num(j) + "] = " + Num(a) +
                               " must be within +-azimuth_fov_deg/2 = " +
                               Num(half_fov));
      }
      if (j > 0 && a <= beam_angles_deg[j - 1]) {
        return Fail(error, "beam_angles_deg[" + Num(j) + "] = " + Num(a) +
                               " must be > beam_angles_deg[" + Num(j - 1) +
                               "] = " + Num(beam_angles_deg[j - 1]) +
                               " (strictly increasing)");
      }
    }
  }
  return true;
}

SonarModel::SonarModel(const SonarGeometry& geometry) : geometry_(geometry) {
  std::string error;
  CHECK(geometry_.Check(&error)) << error;
  range_step_m_ = (geometry_.range_max_m - geometry_.range_min_m) /
                  geometry_.num_range_bins;
  max_elevation_rad_ = DegToRad(geometry_.elevation_aperture_deg) / 2.0;
  beam_rad_.resize(geometry_.num_beams);
  if (geometry_.beam_angles_deg.empty()) {
    const double fov = DegToRad(geometry_.azimuth_fov_deg);
    const double step = fov / geometry_.num_beams;
    for (int j = 0; j < geometry_.num_beams; ++j) {
      beam_rad_[j] = -fov / 2.0 + (j + 0.5) * step;
    }
  } else {
    for (int j = 0; j < geometry_.num_beams; ++j) {
      beam_rad_[j] = DegToRad(geometry_.beam_angles_deg[j]);
    }
  }
  beam_cos_.resize(geometry_.num_beams);
  beam_sin_.resize(geometry_.num_beams);
  for (int j = 0; j < geometry_.num_beams; ++j) {
    beam_cos_[j] = std::cos(beam_rad_[j]);
    beam_sin_[j] = std::sin(beam_rad_[j]);
  }
  tan_max_elevation_ = std::tan(max_elevation_rad_);
}

double SonarModel::mean_beam_spacing_rad() const {
  return (beam_rad_.back() - beam_rad_.front()) / (cols() - 1);
}

}  // namespace fls3d
