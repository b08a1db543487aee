#include "datasets/random.h"

#include <cmath>

namespace fls3d {

double Random::Normal() {
  // 1 - U lies in (0, 1], so the logarithm is finite.
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log(u1)) *
         std::cos(2.0 * 3.14159265358979323846 * u2);
}

double Random::UnitMeanGamma(double shape) {
  // Marsaglia & Tsang (2000); for shape < 1 use Gamma(a) = Gamma(a + 1)
  // U^(1/a).
  double boost = 1.0;
  double a = shape;
  if (a < 1.0) {
    boost = std::pow(1.0 - Uniform(), 1.0 / a);
    a += 1.0;
  }
  const double d = a - 1.0 / 3.0;
  const double c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    double x, v;
    do {
      x = Normal();
      v = 1.0 + c * x;
    } while (v <= 0.0);
    v = v * v * v;
    const double u = 1.0 - Uniform();
    if (std::log(u) < 0.5 * x * x + d - d * v + d * std::log(v)) {
      return boost * d * v / shape;
    }
  }
}

}  // namespace fls3d
