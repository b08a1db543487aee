#include "solver/elevation_pyramid.h"

#include <cmath>
#include <limits>

namespace fls3d {
namespace {

Image Halve(const Image& fine, int rows, int cols) {
  Image coarse(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      coarse(i, j) =
          0.25f * (fine(2 * i, 2 * j) + fine(2 * i, 2 * j + 1) +
                   fine(2 * i + 1, 2 * j) + fine(2 * i + 1, 2 * j + 1));
    }
  }
  return coarse;
}

}  // namespace

bool HalveProblem(const ElevationProblemData& fine, CoarseProblem* coarse) {
  const SonarModel& sonar = *fine.sonar;
  const int rows = sonar.rows() / 2, cols = sonar.cols() / 2;
  if (rows < 4 || cols < 4) return false;
  SonarGeometry g = sonar.geometry();
  // Odd last rows or beams are dropped; bin and beam centres are the
  // midpoints of the fine pairs.
  g.range_max_m = g.range_min_m + 2 * rows * sonar.range_resolution_m();
  g.num_range_bins = rows;
  g.num_beams = cols;
  g.beam_angles_deg.resize(cols);
  for (int j = 0; j < cols; ++j) {
    g.beam_angles_deg[j] =
        RadToDeg(0.5 * (sonar.beam_azimuths_rad()[2 * j] +
                        sonar.beam_azimuths_rad()[2 * j + 1]));
  }
  coarse->sonar = std::make_unique<SonarModel>(g);
  ElevationProblemData& data = coarse->data;
  data.sonar = coarse->sonar.get();
  data.target = Halve(fine.target, rows, cols);
  data.mask = Mask(rows, cols);
  const int fine_cols = sonar.cols();
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      bool all = true;
      for (int d = 0; d < 4; ++d) {
        all = all && fine.mask[static_cast<size_t>(2 * i + d / 2) * fine_cols +
                               2 * j + d % 2] != 0;
      }
      data.mask[static_cast<size_t>(i) * cols + j] = all ? 1 : 0;
    }
  }
  data.sources.clear();
  for (const ElevationSource& s : fine.sources) {
    data.sources.push_back({Halve(s.image, rows, cols), s.source_from_target,
                            s.motion_prior_sigma});
  }
  return true;
}

Image UpsampleElevation(const Image& coarse, int fine_rows, int fine_cols) {
  Image fine(fine_rows, fine_cols, std::numeric_limits<float>::quiet_NaN());
  for (int i = 0; i < fine_rows; ++i) {
    // Fine centre i lies at coarse coordinate (i + 0.5) / 2 - 0.5.
    const double r = (i - 0.5) / 2.0;
    const int r0 = static_cast<int>(std::floor(r));
    const double fr = r - r0;
    for (int j = 0; j < fine_cols; ++j) {
      const double c = (j - 0.5) / 2.0;
      const int c0 = static_cast<int>(std::floor(c));
      const double fc = c - c0;
      double sum = 0.0, weight = 0.0;
      for (int d = 0; d < 4; ++d) {
        const int rr = r0 + d / 2, cc = c0 + d % 2;
        if (rr < 0 || cc < 0 || rr >= coarse.rows() || cc >= coarse.cols()) {
          continue;
        }
        const float v = coarse(rr, cc);
        if (!std::isfinite(v)) continue;
        const double w = (d / 2 ? fr : 1 - fr) * (d % 2 ? fc : 1 - fc);
        sum += w * v;
        weight += w;
      }
      if (weight > 1e-9) fine(i, j) = static_cast<float>(sum / weight);
    }
  }
  return fine;
}

}  // namespace fls3d
