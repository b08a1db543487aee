#include "solver/residual_noise.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/inverse_warp.h"
#include "util/statistics.h"

namespace fls3d {
namespace {

// Standardized residuals are clipped here before correlating them.
constexpr double kClip = 3.0;

// 1 / (4 f(0)²) of the residuals in units of scale², f their density at
// the centre, from the share within ±scale / 2 (π / 2 for a Gaussian; 1
// when nothing is seen).
double L1VarianceFactor(const std::vector<double>& residuals, double scale) {
  if (residuals.empty() || !(scale > 0.0)) return 1.0;
  std::vector<double> sorted = residuals;
  const double centre = UpperMedian(&sorted);
  int inside = 0;
  for (double e : residuals) inside += std::abs(e - centre) < 0.5 * scale;
  const double density = std::max(inside, 1) / double(residuals.size());
  return 1.0 / (4.0 * density * density);
}

// Correlation of neighbouring standardized residuals along `axis`;
// `z[s * n_pixels + p]` is NaN where source s does not see image pixel p.
double NeighbourCorrelation(const std::vector<double>& z, int rows, int cols,
                            int num_sources, int axis) {
  const int di = axis == 0 ? 1 : 0, dj = axis == 0 ? 0 : 1;
  const size_t n_pixels = static_cast<size_t>(rows) * cols;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, count = 0;
  for (int s = 0; s < num_sources; ++s) {
    const double* zs = z.data() + s * n_pixels;
    for (int i = 0; i + di < rows; ++i) {
      for (int j = 0; j + dj < cols; ++j) {
        const double a = zs[static_cast<size_t>(i) * cols + j];
        const double b = zs[static_cast<size_t>(i + di) * cols + j + dj];
        if (std::isnan(a) || std::isnan(b)) continue;
        sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b;
        count += 1;
      }
    }
  }
  if (count < 2) return 0.0;
  const double va = saa / count - (sa / count) * (sa / count);
  const double vb = sbb / count - (sb / count) * (sb / count);
  if (!(va > 0.0 && vb > 0.0)) return 0.0;
  return (sab / count - (sa / count) * (sb / count)) / std::sqrt(va * vb);
}

// Blocks up to this many pixels a side (a 512x128 image holds 16 of 32).
constexpr int kMaxBlock = 32;

// score_inflation from u (NaN: not solved or not seen by any source).
std::vector<double> ScoreInflation(const std::vector<double>& u, int rows,
                                   int cols) {
  std::vector<double> inflation;
  for (int b = 1; b <= kMaxBlock && b <= std::min(rows, cols); b *= 2) {
    double pooled = 0.0, independent = 0.0;
    for (int i0 = 0; i0 + b <= rows; i0 += b) {
      for (int j0 = 0; j0 + b <= cols; j0 += b) {
        double sum = 0.0, sum_squares = 0.0;
        int count = 0;
        for (int i = i0; i < i0 + b; ++i) {
          for (int j = j0; j < j0 + b; ++j) {
            const double x = u[static_cast<size_t>(i) * cols + j];
            if (std::isnan(x)) continue;
            sum += x, sum_squares += x * x, ++count;
          }
        }
        if (2 * count < b * b) continue;
        pooled += sum * sum, independent += sum_squares;
      }
    }
    if (!(independent > 0.0)) break;
    inflation.push_back(pooled / independent);
  }
  return inflation;
}

}  // namespace

double PoolingInflation(const ResidualNoise& noise, double num_pooled) {
  const std::vector<double>& f = noise.score_inflation;
  const double n = std::max(1.0, num_pooled);
  if (f.empty()) return 1.0;
  const double level = 0.5 * std::log2(n);  // log2 B
  double log_f;
  auto log_at = [&](size_t k) { return std::log2(std::max(f[k], 1e-3)); };
  if (f.size() == 1) {
    log_f = log_at(0);
  } else {
    const size_t k =
        std::min(f.size() - 2, static_cast<size_t>(std::max(0.0, level)));
    log_f = log_at(k) + (log_at(k + 1) - log_at(k)) * (level - k);
  }
  return std::clamp(std::exp2(log_f), 1.0, n);
}

void MeasureResidualNoise(const ElevationProblemData& data,
                          const UnknownIndex& index,
                          const std::vector<double>& phi,
                          const WarpCache& cache, ResidualNoise* noise) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const int num_sources = cache.num_sources();
  const size_t n_pixels = static_cast<size_t>(rows) * cols;
  *noise = ResidualNoise();
  noise->scale.assign(num_sources, 0.0);
  noise->num_seen.assign(num_sources, 0);
  noise->l1_variance_factor.assign(num_sources, 1.0);
  noise->information.assign(phi.size(), 0.0);
  // Residuals per source image pixel (NaN: not seen), then standardized.
  std::vector<double> e(num_sources * n_pixels,
                        std::numeric_limits<double>::quiet_NaN());
  for (int s = 0; s < num_sources; ++s) {
    const InverseWarp warp(sonar, data.sources[s].source_from_target);
    std::vector<double> seen;
    for (size_t p = 0; p < n_pixels; ++p) {
      const int v = index[p];
      if (v < 0) continue;
      const int i = static_cast<int>(p / cols), j = static_cast<int>(p % cols);
      if (!warp.Warp(i, j, phi[v]).inside) continue;
      const double r = data.target(i, j) - cache.intensity(cache.Slot(v, s));
      e[s * n_pixels + p] = r;
      seen.push_back(r);
    }
    noise->num_seen[s] = static_cast<int>(seen.size());
    noise->scale[s] = MadScale(seen);
    noise->l1_variance_factor[s] = L1VarianceFactor(seen, noise->scale[s]);
  }
  for (int s = 0; s < num_sources; ++s) {
    const double scale = noise->scale[s];
    const double variance = noise->l1_variance_factor[s] * scale * scale;
    for (size_t p = 0; p < n_pixels; ++p) {
      double& z = e[s * n_pixels + p];
      if (std::isnan(z)) continue;
      if (!(scale > 0.0)) {  // a noise-free source: no finite likelihood
        z = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      z = std::clamp(z / scale, -kClip, kClip);
      const double g = cache.derivative(cache.Slot(index[p], s));
      noise->information[index[p]] += g * g / variance;
    }
  }
  std::vector<double> score(n_pixels, std::numeric_limits<double>::quiet_NaN());
  for (int s = 0; s < num_sources; ++s) {
    for (size_t p = 0; p < n_pixels; ++p) {
      const double z = e[s * n_pixels + p];
      if (std::isnan(z)) continue;
      score[p] = (std::isnan(score[p]) ? 0.0 : score[p]) + z;
    }
  }
  noise->score_inflation = ScoreInflation(score, rows, cols);
  for (int axis = 0; axis < 2; ++axis) {
    noise->correlation[axis] =
        NeighbourCorrelation(e, rows, cols, num_sources, axis);
  }
}

}  // namespace fls3d
