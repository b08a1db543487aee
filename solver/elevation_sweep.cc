#include "solver/elevation_sweep.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/inverse_warp.h"
#include "util/check_error.h"
#include "util/thread_pool.h"

namespace fls3d {

bool ElevationSweepOptions::Check(std::string* error) const {
  using check::Fail;
  if (num_hypotheses < 2) {
    return Fail(error, "num_hypotheses = " + std::to_string(num_hypotheses) +
                           " must be >= 2");
  }
  if (window_radius < 0) {
    return Fail(error, "window_radius = " + std::to_string(window_radius) +
                           " must be >= 0");
  }
  if (num_threads < 1) {
    return Fail(error, "num_threads = " + std::to_string(num_threads) +
                           " must be >= 1");
  }
  return true;
}

void FindSeenPixels(const ElevationSweepOptions& options,
                    const ElevationProblemData& data, Mask* seen) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const double bound = sonar.max_elevation_rad();
  const int k_count = options.num_hypotheses;
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  *seen = Mask(rows, cols);
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p]) continue;
      for (int k = 0; k < k_count && !(*seen)[p]; ++k) {
        const double phi = -bound + k * 2.0 * bound / (k_count - 1);
        for (const InverseWarp& warp : warps) {
          if (warp.Warp(i, j, phi).inside) {
            (*seen)[p] = 1;
            break;
          }
        }
      }
    }
  });
}

namespace {

// Per mask pixel p and hypothesis k, cost[p * K + k]: the mean photometric
// L1 error over the sources that see the pixel at φ_k; a hypothesis no
// source sees costs the largest possible error, so that it loses against
// any seen one but the pixel is still defined. Counts the seen hypotheses.
std::vector<float> HypothesisCosts(const ElevationSweepOptions& options,
                                   const ElevationProblemData& data,
                                   std::vector<int>* num_valid_hypotheses) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const int k_count = options.num_hypotheses;
  const double bound = sonar.max_elevation_rad();
  const double step = 2.0 * bound / (k_count - 1);
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  constexpr float kUnseenCost = 1.0f;
  const size_t n = static_cast<size_t>(rows) * cols;
  std::vector<float> cost(n * k_count, kUnseenCost);
  num_valid_hypotheses->assign(n, 0);
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p]) continue;
      const double target = data.target(i, j);
      for (int k = 0; k < k_count; ++k) {
        const double phi = -bound + k * step;
        double sum = 0.0;
        int seen = 0;
        for (size_t s = 0; s < warps.size(); ++s) {
          double intensity;
          if (warps[s].WarpAndSample(data.sources[s].image, i, j, phi,
                                     &intensity)) {
            sum += std::abs(target - intensity);
            ++seen;
          }
        }
        if (seen > 0) {
          cost[p * k_count + k] = static_cast<float>(sum / seen);
          ++(*num_valid_hypotheses)[p];
        }
      }
    }
  });
  return cost;
}

// The costs summed along each row over the window's columns (mask pixels
// only): the first pass of the separable box aggregation.
std::vector<float> SumAlongRows(const ElevationSweepOptions& options,
                                const ElevationProblemData& data,
                                const std::vector<float>& cost) {
  const int rows = data.sonar->rows(), cols = data.sonar->cols();
  const int k_count = options.num_hypotheses;
  const int radius = options.window_radius;
  std::vector<float> horizontal(cost.size(), 0.0f);
  ParallelFor(rows, options.num_threads, [&](int i) {
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      for (int dj = -radius; dj <= radius; ++dj) {
        const int jj = j + dj;
        if (jj < 0 || jj >= cols) continue;
        const size_t q = static_cast<size_t>(i) * cols + jj;
        if (!data.mask[q]) continue;
        for (int k = 0; k < k_count; ++k) {
          horizontal[p * k_count + k] += cost[q * k_count + k];
        }
      }
    }
  });
  return horizontal;
}

// The hypothesis of least window cost, refined by the parabola through its
// neighbours' costs: its index in hypothesis steps, fractional.
double SubStepMinimum(const std::vector<float>& window) {
  const int k_count = static_cast<int>(window.size());
  const int best = static_cast<int>(
      std::min_element(window.begin(), window.end()) - window.begin());
  double offset = 0.0;
  if (best > 0 && best < k_count - 1) {
    const double a = window[best - 1], b = window[best], c = window[best + 1];
    const double curvature = a - 2.0 * b + c;
    if (curvature > 0.0) offset = 0.5 * (a - c) / curvature;
  }
  return best + offset;
}

}  // namespace

void SweepElevation(const ElevationSweepOptions& options,
                    const ElevationProblemData& data,
                    ElevationSweepResult* result) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const int k_count = options.num_hypotheses;
  const double bound = sonar.max_elevation_rad();
  const double step = 2.0 * bound / (k_count - 1);
  const std::vector<float> cost =
      HypothesisCosts(options, data, &result->num_valid_hypotheses);
  // Box aggregation over mask pixels: separable sums, rows then columns.
  const std::vector<float> horizontal = SumAlongRows(options, data, cost);
  const int radius = options.window_radius;
  result->elevation_rad =
      Image(rows, cols, std::numeric_limits<float>::quiet_NaN());
  result->seen = Mask(rows, cols);
  ParallelFor(rows, options.num_threads, [&](int i) {
    std::vector<float> window(k_count);
    for (int j = 0; j < cols; ++j) {
      const size_t p = static_cast<size_t>(i) * cols + j;
      if (!data.mask[p] || result->num_valid_hypotheses[p] == 0) continue;
      std::fill(window.begin(), window.end(), 0.0f);
      for (int di = -radius; di <= radius; ++di) {
        const int ii = i + di;
        if (ii < 0 || ii >= rows) continue;
        const size_t q = static_cast<size_t>(ii) * cols + j;
        for (int k = 0; k < k_count; ++k) {
          window[k] += horizontal[q * k_count + k];
        }
      }
      const double phi = -bound + SubStepMinimum(window) * step;
      result->elevation_rad(i, j) =
          static_cast<float>(std::min(std::max(phi, -bound), bound));
      result->seen[p] = 1;
    }
  });
}

}  // namespace fls3d
