#include "solver/elevation_sweep.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <thread>

#include "solver/check_error.h"
#include "solver/inverse_warp.h"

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

namespace {

// Runs body(row) for every row on `threads` threads, rows interleaved.
template <typename Body>
void ParallelRows(int rows, int threads, const Body& body) {
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      for (int i = t; i < rows; i += threads) body(i);
    });
  }
  for (std::thread& thread : pool) thread.join();
}

}  // namespace

void FindSeenPixels(const ElevationSweepOptions& options,
                    const ElevationProblemData& data,
                    std::vector<uint8_t>* seen) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const double bound = sonar.max_elevation_rad();
  const int k_count = options.num_hypotheses;
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  seen->assign(static_cast<size_t>(rows) * cols, 0);
  ParallelRows(rows, options.num_threads, [&](int i) {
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

void SweepElevation(const ElevationSweepOptions& options,
                    const ElevationProblemData& data,
                    ElevationSweepResult* result) {
  const SonarModel& sonar = *data.sonar;
  const int rows = sonar.rows(), cols = sonar.cols();
  const int k_count = options.num_hypotheses;
  const double bound = sonar.max_elevation_rad();
  const double step = 2.0 * bound / (k_count - 1);
  std::vector<InverseWarp> warps;
  for (const ElevationSource& s : data.sources) {
    warps.emplace_back(sonar, s.source_from_target);
  }
  // A hypothesis no source sees costs the largest possible L1 error, so that
  // it loses against any seen one but the pixel is still defined.
  constexpr float kUnseenCost = 1.0f;
  const size_t n = static_cast<size_t>(rows) * cols;
  std::vector<float> cost(n * k_count, kUnseenCost);
  result->num_valid_hypotheses.assign(n, 0);
  ParallelRows(rows, options.num_threads, [&](int i) {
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
          ++result->num_valid_hypotheses[p];
        }
      }
    }
  });
  // Box aggregation over mask pixels: separable sums, rows then columns.
  const int radius = options.window_radius;
  std::vector<float> horizontal(n * k_count, 0.0f);
  ParallelRows(rows, options.num_threads, [&](int i) {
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
  result->elevation_rad =
      Image(rows, cols, std::numeric_limits<float>::quiet_NaN());
  result->seen.assign(n, 0);
  ParallelRows(rows, options.num_threads, [&](int i) {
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
      const int best = static_cast<int>(
          std::min_element(window.begin(), window.end()) - window.begin());
      double offset = 0.0;
      if (best > 0 && best < k_count - 1) {
        const double a = window[best - 1], b = window[best],
                     c = window[best + 1];
        const double curvature = a - 2.0 * b + c;
        if (curvature > 0.0) offset = 0.5 * (a - c) / curvature;
      }
      const double phi = -bound + (best + offset) * step;
      result->elevation_rad(i, j) =
          static_cast<float>(std::min(std::max(phi, -bound), bound));
      result->seen[p] = 1;
    }
  });
}

}  // namespace fls3d
