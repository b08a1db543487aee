// The one image sampler of fls3d: bilinear interpolation at continuous pixel
// coordinates (integers are pixel centres), differentiable in the coordinates
// so that it runs on double and on ceres::Jet. Shared by the warp, the costs,
// the simulator checks and every other place that samples an image.
#ifndef FLS3D_SOLVER_BILINEAR_SAMPLER_H_
#define FLS3D_SOLVER_BILINEAR_SAMPLER_H_

#include <algorithm>
#include <cmath>

#include "solver/image.h"
#include "solver/scalar.h"

namespace fls3d {

// Samples `image` at (row, col). Coordinates outside [0, rows-1] × [0, cols-1]
// are clamped to the border (edge replication), so the half-pixel rim of the
// fan samples the outer pixels; callers decide separately whether a
// coordinate is inside the fan (SonarModel::InImage). The derivative with
// respect to the coordinates is that of the bilinear patch containing the
// point (zero across a clamped direction).
template <typename T>
T SampleBilinear(const Image& image, const T& row, const T& col) {
  const int last_row = image.rows() - 1;
  const int last_col = image.cols() - 1;
  const T r = std::min(std::max(row, T(0.0)), T(last_row));
  const T c = std::min(std::max(col, T(0.0)), T(last_col));
  int r0 = static_cast<int>(std::floor(ScalarValue(r)));
  int c0 = static_cast<int>(std::floor(ScalarValue(c)));
  r0 = std::min(r0, std::max(last_row - 1, 0));
  c0 = std::min(c0, std::max(last_col - 1, 0));
  const int r1 = std::min(r0 + 1, last_row);
  const int c1 = std::min(c0 + 1, last_col);
  const T fr = r - T(r0);
  const T fc = c - T(c0);
  const T top = T(image(r0, c0)) + fc * T(image(r0, c1) - image(r0, c0));
  const T bottom = T(image(r1, c0)) + fc * T(image(r1, c1) - image(r1, c0));
  return top + fr * (bottom - top);
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_BILINEAR_SAMPLER_H_
