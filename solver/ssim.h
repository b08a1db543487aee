// SSIM (Wang et al. 2004) of two 3x3 windows with population statistics, as
// in the self-supervised depth literature the paper builds on (monodepth's
// 3x3 average pooling), C1 = 0.01², C2 = 0.03² for intensities in [0, 1].
// The one home of the SSIM formula: the solver's cost and every check use it.
#ifndef FLS3D_SOLVER_SSIM_H_
#define FLS3D_SOLVER_SSIM_H_

namespace fls3d {

constexpr double kSsimC1 = 0.01 * 0.01;
constexpr double kSsimC2 = 0.03 * 0.03;

// SSIM of the n-element windows x and y (n = 9 for 3x3).
template <typename T, typename U>
T Ssim(const U* x, const T* y, int n) {
  T mean_x(0.0), mean_y(0.0);
  for (int k = 0; k < n; ++k) {
    mean_x += T(x[k]);
    mean_y += y[k];
  }
  mean_x /= T(n);
  mean_y /= T(n);
  T var_x(0.0), var_y(0.0), cov(0.0);
  for (int k = 0; k < n; ++k) {
    const T dx = T(x[k]) - mean_x;
    const T dy = y[k] - mean_y;
    var_x += dx * dx;
    var_y += dy * dy;
    cov += dx * dy;
  }
  var_x /= T(n);
  var_y /= T(n);
  cov /= T(n);
  return ((T(2.0) * mean_x * mean_y + T(kSsimC1)) *
          (T(2.0) * cov + T(kSsimC2))) /
         ((mean_x * mean_x + mean_y * mean_y + T(kSsimC1)) *
          (var_x + var_y + T(kSsimC2)));
}

}  // namespace fls3d

#endif  // FLS3D_SOLVER_SSIM_H_
