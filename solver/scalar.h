// Helpers that let one templated formula run on double and on ceres::Jet.
#ifndef FLS3D_SOLVER_SCALAR_H_
#define FLS3D_SOLVER_SCALAR_H_

#include <ceres/jet.h>

namespace fls3d {

// The value part of a scalar, without derivatives.
inline double ScalarValue(double x) { return x; }
template <typename T, int N>
inline double ScalarValue(const ceres::Jet<T, N>& x) {
  return ScalarValue(x.a);
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SCALAR_H_
